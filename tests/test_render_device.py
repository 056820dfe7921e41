"""Choosing the EGL device: the GPU when there is one, the software rasteriser otherwise."""

from __future__ import annotations

import pytest

from puppeteer.render.context import is_software, pick_device


class FakeContext:
    def __init__(self, renderer: str) -> None:
        self.info = {"GL_RENDERER": renderer}
        self.released = False

    def release(self) -> None:
        self.released = True


def devices(*renderers: str):
    made: list[FakeContext] = []

    def create(index: int) -> FakeContext:
        if index >= len(renderers):
            raise Exception(f"requested device index {index}, but found {len(renderers)} devices")
        made.append(FakeContext(renderers[index]))
        return made[-1]
    return create, made


def test_a_gpu_listed_after_the_software_device_is_chosen():
    create, made = devices("llvmpipe (LLVM 15.0.6, 256 bits)", "NVIDIA GeForce RTX 3060/PCIe/SSE2")
    ctx = pick_device(create)
    assert ctx.info["GL_RENDERER"].startswith("NVIDIA")
    assert made[0].released and not ctx.released


def test_the_first_gpu_wins_and_later_devices_are_not_opened():
    create, made = devices("AMD Radeon RX 6600", "llvmpipe", "NVIDIA")
    assert pick_device(create).info["GL_RENDERER"] == "AMD Radeon RX 6600" and len(made) == 1


def test_without_a_gpu_the_software_device_is_kept():
    create, made = devices("llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe")
    ctx = pick_device(create)
    assert ctx is made[0] and not ctx.released and made[1].released


def test_no_device_at_all_raises_the_drivers_error():
    create, _ = devices()
    with pytest.raises(Exception, match="found 0 devices"):
        pick_device(create)


@pytest.mark.parametrize("name, soft", [("llvmpipe (LLVM 15.0.6, 256 bits)", True), ("Mesa softpipe", True),
                                        ("SwiftShader Device", True), ("NVIDIA GeForce GTX 1080/PCIe/SSE2", False),
                                        ("Mesa Intel(R) UHD Graphics 620 (KBL GT2)", False)])
def test_software_renderers_are_recognised(name, soft):
    assert is_software(name) is soft
