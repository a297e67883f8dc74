"""The budgeted LRU cache and the death watch behind the renderer's caches (no GL)."""

from __future__ import annotations

import gc

import pytest

from bumpkit.gl.lru import DeathWatch, LruCache


def cache_of(budget, **kwargs):
    evicted = []
    cache = LruCache(budget, evict=lambda key, value: evicted.append(key), **kwargs)
    return cache, evicted


def test_past_the_budget_the_least_recently_used_go_first():
    cache, evicted = cache_of(3)
    for key in "abc":
        cache.put(key, key.upper())
    assert cache.get("a") == "A"  # a is now the most recent: b is the oldest
    cache.put("d", "D")
    cache.put("e", "E")
    assert evicted == ["b", "c"]
    assert cache.keys() == ["a", "d", "e"]
    assert cache.get("b") is None and "b" not in cache


def test_costs_are_asked_as_they_are_now():
    sizes = {"a": 4, "b": 4, "c": 4}
    cache, evicted = cache_of(10, cost=lambda key: sizes[key])
    for key in "abc":  # values are their own keys: the cost looks them up
        cache.put(key, key)
    assert evicted == ["a"] and cache.total == 8
    sizes["b"] = 1  # a value that shrank (or grew) is counted as it is
    assert cache.total == 5
    sizes["d"] = 9
    cache.put("d", "d")
    assert evicted == ["a", "b", "c"] and cache.keys() == ["d"]


def test_an_entry_alone_over_the_budget_stays_until_another_comes():
    cache, evicted = cache_of(1, cost=lambda value: value)
    cache.put("big", 5)
    assert cache.keys() == ["big"] and not evicted
    cache.put("next", 1)
    assert evicted == ["big"] and cache.keys() == ["next"]


def test_nothing_is_evicted_while_held_and_the_block_spares_what_it_used():
    cache, evicted = cache_of(2)
    cache.put("old", 0)
    cache.put("older_used", 0)
    with cache.holding():
        cache.get("older_used")
        for key in ("x", "y", "z"):
            cache.put(key, 0)
            assert not evicted
        with cache.holding():  # nested: only the outermost trims
            cache.put("w", 0)
        assert not evicted
    # over budget by 4; "old" is the only entry the block did not use
    assert evicted == ["old"]
    assert set(cache.keys()) == {"older_used", "x", "y", "z", "w"}
    with cache.holding():
        cache.get("z")
    assert cache.keys() == ["w", "z"]  # back to two, the least recently used gone


def test_discard_evicts_pop_does_not_clear_evicts_all():
    cache, evicted = cache_of(10)
    for key in "abcd":
        cache.put(key, key)
    assert cache.pop("a") == "a" and evicted == []
    assert cache.discard("b") and not cache.discard("b") and evicted == ["b"]
    assert cache.discard_where(lambda key: key == "c") == 1 and evicted == ["b", "c"]
    cache.clear()
    assert evicted == ["b", "c", "d"] and len(cache) == 0


def test_a_negative_budget_is_refused():
    with pytest.raises(ValueError):
        LruCache(-1)


class Thing:
    pass


def test_the_watch_queues_the_ids_of_the_dead_once():
    watch = DeathWatch()
    kept, dropped = Thing(), Thing()
    dead_id = id(dropped)
    watch.watch(kept)
    watch.watch(dropped)
    watch.watch(dropped)  # once per object
    assert watch.collect() == set()
    del dropped
    gc.collect()
    assert watch.collect() == {dead_id}
    assert watch.collect() == set()
    watch.unwatch(id(kept))
    kept_id = id(kept)
    del kept
    gc.collect()
    assert kept_id not in watch.collect()


def test_a_reused_id_is_watched_for_its_new_object():
    watch = DeathWatch()
    first = Thing()
    watch.watch(first)
    old_id = id(first)
    del first
    gc.collect()
    assert watch.collect() == {old_id}
    second = Thing()  # whether or not it reuses the id, it is watched
    watch.watch(second)
    second_id = id(second)
    del second
    gc.collect()
    assert watch.collect() == {second_id}
