"""Shader sources: ``#define`` variants of one file."""

from __future__ import annotations

from puppeteer.render.programs import expand, with_defines


def test_defines_follow_the_version_line():
    source = expand("skin.frag")
    variant = with_defines(source, ("WRINKLES", "OTHER"))
    lines = variant.splitlines()
    assert lines[0].startswith("#version")
    assert lines[1:3] == ["#define WRINKLES", "#define OTHER"]
    assert variant.replace("#define WRINKLES\n#define OTHER\n", "") == source
    assert with_defines(source) == source
    assert with_defines("void main() {}\n", ("A",)).startswith("#define A\n")
