"""SMPTE timecode and MIDI Time Code: drop-frame arithmetic, quarter frames and full frames through
the simulated MIDI backend at 24, 25, 29.97 drop-frame and 30 fps, takes stamped, exported,
played out and chased."""

from __future__ import annotations

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.midi import backend
from puppeteer.timecode.mtc import MtcReader, MtcSender, decode_full_frame, full_frame, quarter_frames
from puppeteer.timecode.smpte import RATES, from_number, from_seconds, parse_rate, parse_timecode

SIM = "puppeteer.inputs.midi.simbackend"


@pytest.mark.parametrize("rate", list(RATES.values()), ids=list(RATES))
def test_every_frame_number_round_trips(rate):
    for n in list(range(0, 20000, 7)) + [rate.frames_per_day - 1]:
        tc = from_number(n, rate)
        assert tc.number == n
        assert parse_timecode(str(tc), rate) == tc
    assert from_number(rate.frames_per_day, rate) == from_number(0, rate)        # wraps at 24 h


def test_drop_frame_skips_two_numbers_a_minute_except_each_tenth():
    df = RATES["29.97df"]
    assert str(from_number(1799, df)) == "00:00:59;29"
    assert str(from_number(1800, df)) == "00:01:00;02"                 # ;00 and ;01 do not exist
    assert str(from_number(17982, df)) == "00:10:00;00"                # the tenth minute keeps them
    assert parse_timecode("01:00:00;00", df).number == 107892          # an hour of 29.97 fps frames
    assert abs(parse_timecode("01:00:00;00", df).time - 3600.0) < 0.004   # drop-frame keeps wall time
    with pytest.raises(UserError, match="does not exist in 29.97 drop-frame"):
        parse_timecode("00:01:00;01", df)


def test_bad_timecodes_and_rates_are_one_line():
    with pytest.raises(UserError, match="frames 0-24"):
        parse_timecode("01:00:00:25", RATES["25"])
    with pytest.raises(UserError, match="expected HH:MM:SS:FF"):
        parse_timecode("1 hour", RATES["25"])
    with pytest.raises(UserError, match="valid: 24, 25, 29.97df, 30"):
        parse_rate("23.976")
    assert parse_rate("29.97") is RATES["29.97df"]


@pytest.mark.parametrize("name", list(RATES))
def test_quarter_frames_and_full_frames_through_the_simulated_backend(sim, name):
    """A sender's messages, through a simulated device's port, read back as the timecode sent."""
    rate = RATES[name]
    device = sim.plug("DAW")
    port = backend.open_output("DAW", SIM)
    start = parse_timecode("01:02:03" + (";" if rate.drop else ":") + "04", rate).time
    clock = {"now": 100.0}
    sender = MtcSender(port, rate, lambda: (start + clock["now"] - 100.0, True), clock=lambda: clock["now"])
    state: dict = {}
    for _ in range(4 * 8):                 # eight frames of quarter frames
        clock["now"] += sender.step(state)
    assert device.wait_received(1 + 32)
    messages = list(device.received)
    assert decode_full_frame(messages[0]) == from_seconds(start, rate)      # located first
    reader = MtcReader()
    seen = []
    for k, message in enumerate(messages[1:]):
        reader.feed(message, k / (4 * rate.fps))
        if message.type == "quarter_frame" and message.frame_type == 7:
            seen.append(reader.timecode(k / (4 * rate.fps)))
    assert len(seen) == 4
    # each set names the frame its first piece went out in; read after its last piece, two frames on
    for i, tc in enumerate(seen):
        assert tc == from_seconds(start, rate).plus(2 * i + 2), (i, str(tc))
    assert reader.rate is rate
    port.close()


def test_a_stopped_source_is_located_by_its_full_frame_and_a_gap_stops_the_reader():
    rate = RATES["25"]
    reader = MtcReader()
    reader.feed(full_frame(parse_timecode("10:00:00:00", rate)), 5.0)
    assert not reader.running(5.0) and reader.position(9.0) == 36000.0
    for k, message in enumerate(quarter_frames(parse_timecode("10:00:01:00", rate))):
        reader.feed(message, 6.0 + k / 100)
    assert reader.running(6.1)
    assert reader.position(6.07) == pytest.approx(36001.08)             # + two frames at 25 fps
    assert reader.position(6.17) == pytest.approx(36001.18)             # runs on between pieces
    assert not reader.running(6.07 + 0.3)
    scrambled = quarter_frames(parse_timecode("11:00:00:00", rate))
    for k in (0, 1, 3, 4, 5, 6, 7):                                     # piece 2 lost
        reader.feed(scrambled[k], 7.0)
    assert reader.timecodes == 1                                        # the broken set never counted


def test_a_chased_transport_follows_the_daw(sim):
    from puppeteer.takes.mtcsync import MtcChase
    from puppeteer.takes.transport import Transport
    rate = RATES["30"]
    transport = Transport(60.0, playing=False)
    loop = {"t": 0.0}
    start = parse_timecode("01:00:00:00", rate).time
    chase = MtcChase(transport, lambda: loop["t"], rate, start)
    device = sim.plug("DAW out")
    chase.port = backend.open_input("DAW out", chase.feed, SIM)
    device.send(full_frame(parse_timecode("01:00:12:15", rate)))        # the DAW located at 12.5 s
    chase.step()
    assert not transport.playing and transport.position(0.0) == pytest.approx(12.5)
    device.send(*quarter_frames(parse_timecode("01:00:20:00", rate)))   # and then playing from 20 s
    chase.step()
    assert transport.playing
    assert transport.position(loop["t"]) == pytest.approx(20.0 + 2 / 30, abs=0.05)
    chase.close()


def stamped_take(path, timecode: str, rate: str, frames: int = 6, fps: float = 25.0):
    from puppeteer.face.controls import FaceState
    from puppeteer.mapping.space import mapping_space
    from puppeteer.pipeline.frame import Frame
    from puppeteer.takes.recorder import TakeRecorder
    state = FaceState(mapping_space())
    recorder = TakeRecorder(state.space, path, fps, timecode=lambda: {
        "timecode": timecode, "timecode_rate": rate, "timecode_source": "test"})
    assert recorder.start()
    for i in range(frames):
        state.set("jaw_open", i / frames)
        recorder.on_frame(Frame(i, i / fps, state, []))
    recorder.stop()
    return path


def test_takes_carry_their_start_timecode_into_csv_and_video(tmp_path, cli):
    import imageio_ffmpeg
    from puppeteer.takes.load import load_any
    path = stamped_take(tmp_path / "t.take", "01:00:00:20", "25")
    take = load_any(path)
    assert str(take.timecode) == "01:00:00:20"
    assert [str(take.timecode_at(i)) for i in (0, 4, 5)] == ["01:00:00:20", "01:00:00:24", "01:00:01:00"]
    csv, video = tmp_path / "t.csv", tmp_path / "t.mp4"
    result = cli("export", str(path), "--csv", str(csv), "--video", str(video), "--fps", "25",
                 "--size", "64x64", "--quiet")
    assert result.returncode == 0, result.stderr
    rows = csv.read_text().splitlines()
    assert rows[0].split(",")[:2] == ["time", "timecode"]
    assert [r.split(",")[1] for r in rows[1:]] == [f"01:00:0{s}:{f:02d}" for s, f in
                                                   ((0, 20), (0, 21), (0, 22), (0, 23), (0, 24), (1, 0))]
    import subprocess
    probe = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(video)],
                           capture_output=True, text=True)
    assert "timecode        : 01:00:00:20" in probe.stderr


def test_a_recorder_without_mtc_stamps_the_wall_clock(sim):
    from puppeteer.takes import format as fmt
    from puppeteer.takes.mtcsync import RecordTimecode
    from puppeteer.mapping.space import mapping_space
    header = fmt.header(mapping_space(), 60.0, now=1_700_000_000.25)
    assert header["timecode_rate"] == "30" and header["timecode_source"] == "wall clock"
    tc = parse_timecode(header["timecode"], RATES["30"])
    import time as _time
    local = _time.localtime(1_700_000_000)
    assert (tc.hours, tc.minutes, tc.seconds, tc.frames) == (local.tm_hour, local.tm_min, local.tm_sec, 7)
    device = sim.plug("DAW")
    chased = RecordTimecode(RATES["25"], "DAW", wait=1.0, open_input=lambda n, cb: backend.open_input(n, cb, SIM))
    device.send(full_frame(parse_timecode("10:00:00:00", RATES["24"])))
    assert chased() == {"timecode": "10:00:00:00", "timecode_rate": "24", "timecode_source": "mtc:DAW"}
    chased.close()
    silent = RecordTimecode(RATES["25"], "DAW", wait=0.05, open_input=lambda n, cb: backend.open_input(n, cb, SIM))
    assert silent()["timecode_source"] == "wall clock" and "no MIDI Time Code" in silent.note
    silent.close()


def test_play_sends_mtc_a_daw_can_follow(tmp_path, sim, monkeypatch):
    from puppeteer.pipeline.clock import FixedClock
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.takes.load import load_any
    from puppeteer.app.playback import PlayOptions, play
    monkeypatch.setenv("MIDO_BACKEND", SIM)
    device = sim.plug("DAW in")
    take = load_any(stamped_take(tmp_path / "t.take", "02:00:00:00", "25", frames=50))
    surface = OffscreenSurface((64, 64))
    try:
        play(take, surface, PlayOptions((64, 64), samples=0, overlay=False, panel=False, mtc_out="DAW in"),
             FixedClock(25.0), frames=10)
    finally:
        surface.close()
    messages = list(device.received)
    reader = MtcReader()
    for k, message in enumerate(messages):
        reader.feed(message, k / 100.0)
    tc = reader.timecode(len(messages) / 100.0)
    assert tc is not None and tc.rate is RATES["25"] and tc.hours == 2 and tc.minutes == 0
    surface = OffscreenSurface((64, 64))
    try:
        with pytest.raises(UserError, match="MIDI ports here: DAW in"):
            play(take, surface, PlayOptions((64, 64), samples=0, mtc_out="no such port"), FixedClock(25.0), frames=1)
    finally:
        surface.close()
