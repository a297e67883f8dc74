"""Caches of GPU resources kept within a budget, least recently used out first, and the
watch that tells a cache keyed by ``id(obj)`` when ``obj`` has died.

A draw must not lose, halfway through, a resource it has already bound, so inside
``with cache.holding():`` (one frame) nothing is evicted; when the outermost block ends,
entries are evicted, least recently used first, until the costs add up to the budget
again, sparing those the frame used. Between frames a cache therefore holds at most
``max(budget, what the last frame used)``.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from typing import Callable, Hashable


class LruCache:
    """Values by key in least-recently-used order, within ``budget`` (the sum of ``cost``).

    ``cost(value)`` is asked whenever the total is needed, so a value that grows (a map
    set that makes another texture) is counted as it is now; without ``cost`` every entry
    counts 1 and the budget is a number of entries. ``evict(key, value)`` is
    called for every entry that leaves through the budget, :meth:`discard` or
    :meth:`clear`, so that the owner releases what the value holds; :meth:`pop` removes an
    entry without calling it.
    """

    def __init__(self, budget: float, *, cost: Callable[[object], float] | None = None,
                 evict: Callable[[Hashable, object], None] = lambda key, value: None):
        if budget < 0:
            raise ValueError(f"cache budget {budget}: must be >= 0")
        self.budget = budget
        self._cost = cost
        self._evict = evict
        self._entries: OrderedDict[Hashable, object] = OrderedDict()
        self._holds = 0
        self._used: set = set()  # keys used inside the current holding() block

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, key) -> bool:
        return key in self._entries

    def keys(self) -> list:
        """The keys, least recently used first."""
        return list(self._entries)

    def items(self) -> list[tuple]:
        return list(self._entries.items())

    def peek(self, key, default=None):
        """The value without marking it used."""
        return self._entries.get(key, default)

    @property
    def total(self) -> float:
        if self._cost is None:
            return len(self._entries)
        return sum(self._cost(value) for value in self._entries.values())

    def get(self, key, default=None):
        """The value, now the most recently used; ``default`` if absent."""
        if key not in self._entries:
            return default
        self._entries.move_to_end(key)
        self._touch(key)
        return self._entries[key]

    def put(self, key, value) -> None:
        """Add (or replace, without evicting the old value) an entry as the most recently
        used, then keep to the budget (at once outside :meth:`holding`, sparing ``key``)."""
        self._entries[key] = value
        self._entries.move_to_end(key)
        self._touch(key)
        if not self._holds:
            self.trim(spare={key})

    def pop(self, key, default=None):
        """Remove an entry and return its value; ``evict`` is not called."""
        self._used.discard(key)
        return self._entries.pop(key, default)

    def discard(self, key) -> bool:
        """Remove an entry and let ``evict`` release it; False if there was none."""
        if key not in self._entries:
            return False
        self._evict(key, self.pop(key))
        return True

    def discard_where(self, predicate: Callable[[Hashable], bool]) -> int:
        """:meth:`discard` every key for which ``predicate(key)`` holds; how many."""
        keys = [key for key in self._entries if predicate(key)]
        for key in keys:
            self.discard(key)
        return len(keys)

    def trim(self, spare=()) -> None:
        """Evict least recently used entries, but none in ``spare``, while over budget."""
        spare = set(spare)
        while self.total > self.budget:
            oldest = next((key for key in self._entries if key not in spare), None)
            if oldest is None:
                break
            self.discard(oldest)

    def holding(self) -> "_Holding":
        """A block that evicts nothing; at its end the cache keeps to the budget, sparing
        what the block used (blocks nest; the outermost one trims)."""
        return _Holding(self)

    def begin_hold(self) -> None:
        """Open a :meth:`holding` block by hand (several caches in one frame)."""
        self._holds += 1

    def end_hold(self) -> None:
        """Close a block opened by :meth:`begin_hold`."""
        self._holds -= 1
        if not self._holds:
            used, self._used = self._used, set()
            self.trim(spare=used)

    def clear(self) -> None:
        """Evict every entry."""
        for key in list(self._entries):
            self.discard(key)
        self._used.clear()

    def _touch(self, key) -> None:
        if self._holds:
            self._used.add(key)


class _Holding:
    __slots__ = ("cache",)

    def __init__(self, cache: LruCache):
        self.cache = cache

    def __enter__(self) -> None:
        self.cache.begin_hold()

    def __exit__(self, *exc) -> bool:
        self.cache.end_hold()
        return False


class DeathWatch:
    """Which watched objects have died, for caches keyed by ``id(obj)``.

    An id is reused once its object is gone, so a cache keyed by ids must drop an entry
    when its object dies. The death is only queued here (:func:`weakref.finalize`): the
    owner collects the queue at a safe point, because GL objects must be released with
    their context current, not from whatever code a garbage collection interrupts.
    Collect before every lookup: an object that reuses an id was made after its old
    owner died, so the queue names the old one by then.
    """

    def __init__(self):
        self._dead: list[int] = []  # the finalizers' only reference: not the owner itself
        self._watches: dict[int, weakref.finalize] = {}

    def watch(self, obj) -> None:
        """Queue ``id(obj)`` when ``obj`` dies (once per object)."""
        key = id(obj)
        watch = self._watches.get(key)
        if watch is not None and watch.alive:
            return
        watch = weakref.finalize(obj, self._dead.append, key)
        watch.atexit = False
        self._watches[key] = watch

    def unwatch(self, key: int) -> None:
        """Stop watching the object with this id."""
        watch = self._watches.pop(key, None)
        if watch is not None:
            watch.detach()

    def collect(self) -> set[int]:
        """The ids of watched objects that died since the last call."""
        dead = set()
        while self._dead:
            key = self._dead.pop()
            watch = self._watches.get(key)
            if watch is not None and not watch.alive:
                del self._watches[key]
            dead.add(key)
        return dead

    def close(self) -> None:
        for watch in self._watches.values():
            watch.detach()
        self._watches.clear()
        self._dead.clear()
