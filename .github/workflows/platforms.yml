# The platform matrix of docs/reference/platforms.md, for GitHub Actions. bumpkit's own CI is
# .ci/run (Debian, EGL on Mesa's llvmpipe, GLX and the viewer under Xvfb); this file is what
# covers the native contexts where students work: WGL on Windows, CGL on macOS.
name: platforms

on:
  push:
  pull_request:
  workflow_dispatch:

jobs:
  linux:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - run: bash .ci/run

  windows:
    # hosted Windows runners have no GPU driver (Windows' own OpenGL 1.1): Mesa's llvmpipe
    # from MSYS2 gives WGL an OpenGL 4.5 core context through GLCONTEXT_WIN_LIBGL
    runs-on: windows-latest
    strategy:
      fail-fast: false
      matrix:
        python: ["3.11", "3.13"]
    env:
      GLCONTEXT_WIN_LIBGL: C:\msys64\mingw64\bin\opengl32.dll
      GALLIUM_DRIVER: llvmpipe
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - uses: msys2/setup-msys2@v2
        with:
          msystem: MINGW64
          release: false
          install: mingw-w64-x86_64-mesa
      - name: install
        run: python -m pip install -e ".[all,dev]"
      - name: the context is WGL
        shell: bash
        run: |
          bumpkit info | tee info.txt
          grep -E '^context +WGL \(native\), EGL failed' info.txt
      - name: render
        run: bumpkit render --preset ggsample09-bump --size 320x240 -o ggsample09-bump.png
      - name: tests
        run: python -m pytest tests/gl tests/render -n 2

  macos:
    # Apple Silicon; CGL gives OpenGL 4.1 core, the most macOS has
    runs-on: macos-14
    strategy:
      fail-fast: false
      matrix:
        python: ["3.11", "3.13"]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - name: install
        run: python -m pip install -e ".[all,dev]"
      - name: the context is CGL, OpenGL 4.1
        run: |
          bumpkit info | tee info.txt
          grep -E '^context +CGL \(native\), EGL failed' info.txt
          grep -E '^OpenGL version +4\.1' info.txt
      - name: render
        run: bumpkit render --preset ggsample09-bump --size 320x240 -o ggsample09-bump.png
      - name: tests
        run: python -m pytest tests/gl tests/render -n 2
