"""Backdrops: a transparent one gives correctly premultiplied edges (no fringe over white or black),
a key colour fills every pixel the face leaves, and exports carry the alpha into PNG and video."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.headless import HeadlessFace
from puppeteer.render.background import parse_backdrop, straight_alpha
from tests.takes_support import write_take

SIZE = (160, 160)


@pytest.fixture(scope="module")
def smile():
    state = FaceState(default_space())
    state.set("expression:happiness", 0.8)
    return state


def render(backdrop: str, state, samples=4, fxaa=False) -> np.ndarray:
    with HeadlessFace(default_rig(), SIZE, "three-quarter", samples=samples, fxaa=fxaa,
                      backdrop=parse_backdrop(backdrop)) as face:
        return np.asarray(face.image(state))


def over(rgba: np.ndarray, colour) -> np.ndarray:
    """Straight-alpha RGBA composited over a solid colour (as an editor does), float 0..255."""
    a = rgba[..., 3:4] / 255.0
    return rgba[..., :3] * a + np.asarray(colour, float) * (1.0 - a)


def test_backdrop_names_and_mistakes():
    assert str(parse_backdrop(None)) == "studio"
    assert parse_backdrop("transparent").alpha
    assert parse_backdrop("#00FF00").colour == (0.0, 1.0, 0.0)
    with pytest.raises(UserError, match="transparent, or a colour as #rrggbb"):
        parse_backdrop("chroma")


def test_straight_alpha_undoes_premultiplication():
    colour = np.array([200, 120, 40])
    for alpha in (255, 192, 128, 64, 3):
        premultiplied = np.round(colour * alpha / 255).astype(np.uint8)
        out = straight_alpha(np.array([[*premultiplied, alpha]], np.uint8))[0]
        assert out[3] == alpha
        assert np.abs(out[:3].astype(int) - colour).max() <= 255 / alpha / 2 + 1
    assert straight_alpha(np.zeros((1, 4), np.uint8)).tolist() == [[0, 0, 0, 0]]


def test_a_transparent_face_over_a_colour_is_the_face_drawn_on_that_colour(smile):
    transparent = render("transparent", smile)
    assert transparent.shape == (*SIZE[::-1], 4)
    alpha = transparent[..., 3]
    assert alpha[0, 0] == 0 and alpha[SIZE[1] // 2, SIZE[0] // 2] == 255
    edge = (alpha > 0) & (alpha < 255)
    assert edge.sum() > 100                                     # an antialiased silhouette
    for colour in ("#ffffff", "#000000"):
        drawn_on = render(colour, smile).astype(float)
        composited = over(transparent.astype(float), [int(colour[i:i + 2], 16) for i in (1, 3, 5)])
        # premultiplied right: the edge over white is as light as the face drawn on white
        assert np.abs(composited - drawn_on)[edge].max() <= 3.0
        assert np.abs(composited - drawn_on).mean() <= 0.05


def test_fxaa_edges_over_white_have_no_dark_fringe(smile):
    """With FXAA the edges depend on what they are found against, so the transparent face over
    white is compared with the face drawn on white as a whole: no systematic darkening at the
    silhouette (a colour left premultiplied, or alpha applied twice, darkens every edge pixel)."""
    transparent = render("transparent", smile, samples=0, fxaa=True).astype(float)
    alpha = transparent[..., 3]
    edge = (alpha > 0) & (alpha < 255)
    assert edge.sum() > 50
    on_white = over(transparent, (255, 255, 255)).mean(axis=2)
    drawn = render("#ffffff", smile, samples=0, fxaa=True).astype(float).mean(axis=2)
    darker = drawn[edge] - on_white[edge]
    assert np.median(darker) <= 2.0 and np.mean(darker) <= 4.0, (np.median(darker), np.mean(darker))
    wrong = over(np.concatenate([transparent[..., :3] * alpha[..., None] / 255, alpha[..., None]], axis=2),
                 (255, 255, 255)).mean(axis=2)                       # what a premultiplication bug gives
    assert np.mean(drawn[edge] - wrong[edge]) > 3 * max(np.mean(darker), 1.0)


def test_a_key_colour_fills_every_pixel_the_face_leaves(smile):
    keyed = render("#00ff00", smile)
    transparent = render("transparent", smile)
    empty = transparent[..., 3] == 0
    assert keyed.shape[-1] == 3 and empty.mean() > 0.3
    assert (keyed[empty] == (0, 255, 0)).all()


@pytest.fixture(scope="module")
def short_take(tmp_path_factory):
    path = tmp_path_factory.mktemp("alpha") / "blink.take"
    return write_take(path, {"zygomatic_major_left": [0.0, 0.5, 1.0]}, fps=10.0)


def test_export_writes_rgba_frames_and_a_video_with_alpha(tmp_path, short_take, cli):
    import imageio_ffmpeg
    frames, video = tmp_path / "frames", tmp_path / "take.mov"
    result = cli("export", str(short_take), "--frames", str(frames), "--video", str(video), "--fps", "10",
                 "--size", "96x96", "--background", "transparent", "--quiet")
    assert result.returncode == 0, result.stderr
    pngs = sorted(frames.glob("frame_*.png"))
    assert len(pngs) == 3
    first = np.asarray(Image.open(pngs[0]))
    assert first.shape == (96, 96, 4) and first[0, 0, 3] == 0 and first[48, 48, 3] == 255
    reader = imageio_ffmpeg.read_frames(str(video), pix_fmt="rgba", bpp=4)
    meta = next(reader)
    decoded = [np.frombuffer(f, np.uint8).reshape(96, 96, 4) for f in reader]
    assert "yuva" in meta.get("pix_fmt", "yuva") and len(decoded) == 3
    assert decoded[0][0, 0, 3] <= 2 and decoded[0][48, 48, 3] >= 253          # ProRes 4444 kept the alpha
    assert np.abs(decoded[0][48, 48, :3].astype(int) - first[48, 48, :3]).max() <= 6


def test_alpha_into_h264_is_one_line(tmp_path, short_take, cli):
    result = cli("export", str(short_take), "--video", str(tmp_path / "take.mp4"), "--background", "transparent")
    assert result.returncode == 2
    assert "H.264 has no alpha" in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "take.mp4").exists()


def test_the_live_window_shows_a_key_colour_for_obs(tmp_path, cli):
    shot = tmp_path / "live.png"
    result = cli("live", "--offscreen", "--frames", "3", "--screenshot", str(shot), "--size", "160x120",
                 "--background", "#00ff00", "--no-overlay")
    assert result.returncode == 0, result.stderr
    pixels = np.asarray(Image.open(shot).convert("RGB"))
    assert tuple(pixels[2, 2]) == (0, 255, 0) and tuple(pixels[-3, -3]) == (0, 255, 0)
    assert tuple(pixels[60, 80]) != (0, 255, 0)                         # the face in the middle
    refused = cli("live", "--offscreen", "--frames", "1", "--background", "transparent")
    assert refused.returncode == 2 and "a live window has no alpha" in refused.stderr
