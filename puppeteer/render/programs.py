"""Build GL programs from the GLSL files in shaders/, with a minimal ``#include``.

Shaders live in files (``shaders/``) so they can be read and edited as GLSL; this module is the
only place that turns them into programs. A line ``#include "name.glsl"`` is replaced by that
file's text (once per program), which keeps shared code such as the sRGB encoding and the light
rig in one place instead of copied into every shader. ``defines`` adds ``#define NAME`` lines
after the ``#version`` line, so one file can hold variants of a shader (``#ifdef NAME``), e.g. the
skin with and without its per-pixel wrinkle shading.
"""

from __future__ import annotations

import re

import moderngl

from puppeteer import resources

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


def expand(filename: str, _seen: set[str] | None = None) -> str:
    """Text of shaders/<filename> with its ``#include`` lines expanded (each file once)."""
    seen = set() if _seen is None else _seen
    seen.add(filename)

    def include(match: re.Match) -> str:
        name = match.group(1)
        if name in seen:
            return f"// {name} already included"
        return expand(name, seen)

    return _INCLUDE.sub(include, resources.shader(filename))


_VERSION = re.compile(r"^\s*#version[^\n]*\n", re.MULTILINE)


def with_defines(source: str, defines: tuple[str, ...] = ()) -> str:
    """``source`` with a ``#define NAME`` line per name right after its ``#version`` line."""
    if not defines:
        return source
    lines = "".join(f"#define {name}\n" for name in defines)
    match = _VERSION.search(source)
    if match is None:
        return lines + source
    return source[:match.end()] + lines + source[match.end():]


def load_program(ctx: moderngl.Context, vertex: str, fragment: str,
                 defines: tuple[str, ...] = ()) -> moderngl.Program:
    """Compile and link shaders/<vertex> and shaders/<fragment> into a program (with ``defines``
    given to both stages)."""
    return ctx.program(vertex_shader=with_defines(expand(vertex), defines),
                       fragment_shader=with_defines(expand(fragment), defines))


def set_uniforms(program: moderngl.Program, **values) -> None:
    """Write uniforms by name, skipping those the compiler optimised away.

    Values may be numbers, tuples, or numpy arrays (matrices as float32 bytes, column-major).
    """
    for name, value in values.items():
        if name not in program:
            continue
        uniform = program[name]
        if isinstance(value, (bytes, bytearray)):
            # The compiler may shorten an array to the elements the shader reads: write those.
            uniform.write(value[:uniform.array_length * uniform.dimension * 4])  # type: ignore[union-attr]  # moderngl-stubs: a program member is typed as a union
        else:
            uniform.value = value  # type: ignore[union-attr]  # moderngl-stubs: a program member is typed as a union
