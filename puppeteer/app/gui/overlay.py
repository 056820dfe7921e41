"""The overlay: what a performer glances at mid-show, in the top-left corner over the face.

Title, frame time and fps, a REC badge; the take playing underneath with its position, speed
and loop; each device with its state (connected / lost /
connecting), event count, losses and junk counters; the physical controls moved in the last
few seconds with their value; the face targets away from rest with their level; and the
messages (device lost, bad config, recording, learn). It takes no mouse input, so dragging
over it still orbits the camera. The help overlay lists the keys and mouse gestures.
"""

from __future__ import annotations

from functools import lru_cache

from imgui_bundle import imgui

GREEN = imgui.ImVec4(0.45, 0.9, 0.45, 1.0)
RED = imgui.ImVec4(1.0, 0.4, 0.35, 1.0)
AMBER = imgui.ImVec4(1.0, 0.8, 0.3, 1.0)
GREY = imgui.ImVec4(0.75, 0.75, 0.75, 1.0)
STATUS_COLOUR = {"connected": GREEN, "lost": RED, "connecting": AMBER, "closed": GREY}
LEVEL_COLOUR = {"error": RED, "warning": AMBER, "info": GREY}
RECENT = 3.0          # seconds a moved control stays listed
MAX_CONTROLS = 6
MAX_TARGETS = 8
BAR = imgui.ImVec2(110.0, 0.0)

PASSIVE = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
           | imgui.WindowFlags_.no_inputs | imgui.WindowFlags_.no_saved_settings
           | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_nav)


def draw_overlay(app) -> None:
    imgui.set_next_window_pos(imgui.ImVec2(10.0, 10.0))
    imgui.set_next_window_bg_alpha(0.55)
    imgui.begin("##overlay", None, PASSIVE)
    ms = app.stats.recent_frame_ms()
    fps = 1000.0 / ms if ms > 0 else 0.0
    imgui.text(f"{app.show.title}")
    latency = app.stats.recent_latency_ms()
    imgui.text(f"frame {ms:5.2f} ms  {fps:5.1f} fps" + (f"  input {latency:5.1f} ms" if latency is not None else ""))
    if app.record.recording:
        imgui.same_line()
        imgui.text_colored(RED, "  REC")
    rows = app.devices.rows()
    imgui.separator()
    if app.transport is not None:
        from puppeteer.takes.transport import status as transport_status  # noqa: PLC0415 - the transport only when a take is played
        imgui.text_colored(AMBER if app.transport.playing else GREY, f"take {app.take_name}")
        imgui.text(transport_status(app.transport, app.loop.time))
        if rows:
            imgui.separator()
    if rows:
        for label, status, events, losses, bad in rows:
            imgui.text_colored(STATUS_COLOUR.get(status, GREY), f"{status:>10}")
            imgui.same_line()
            extra = f"  lost {losses}x" if losses else ""
            extra += f"  junk {bad}" if bad else ""
            imgui.text(f"{label}  {events} ev{extra}")
    elif app.transport is None:
        imgui.text_colored(AMBER, "no devices: play the face with the panel (P)")
    _controls(app)
    _targets(app)
    lines = app.messages.lines()
    if lines:
        imgui.separator()
        for m in lines:
            imgui.text_colored(LEVEL_COLOUR[m.level], m.text)
    imgui.text_colored(GREY, "H: help")
    imgui.end()


class ControlLabels:
    """How the overlay names a physical control: the mapping entry's ``label``, else the control
    as the mapping writes it (``fader3``, ``slider1``), else the profile's name, else the raw
    address. Rebuilt when the engine's mapping changes (a reload, a learn)."""

    def __init__(self) -> None:
        self._mapping = None
        self._names: dict[str, list[tuple[str | None, str]]] = {}

    def __call__(self, engine, device: str, control: str) -> str:
        from puppeteer.inputs.select import selects  # noqa: PLC0415 - input selection only when the overlay names a control
        if engine.mapping is not self._mapping:
            self._mapping = engine.mapping
            self._names = {}
            for b in engine.bindings:
                label = b.spec.options.get("label") or b.spec.control
                self._names.setdefault(b.spec.address, []).append((b.spec.device, label))
        for selector, label in self._names.get(control, ()):
            if selects(selector, device):
                return f"{label}  ({short(device)})"
        return control_label(device, control)


LABELS = ControlLabels()


@lru_cache(maxsize=1024)
def control_label(device: str, control: str) -> str:
    """'fader1 (nanokontrol2)' when a profile knows the port, else the address and port."""
    from puppeteer.inputs import profiles  # noqa: PLC0415 - profiles only when the overlay names a control
    profile = None
    if ":" in control:                    # a MIDI address: the profile may have a name for it
        try:
            profile = profiles.match_port(device)
        except Exception:  # noqa: BLE001 - a profile folder problem must not take the overlay down
            profile = None
    name = profile.name_of(control) if profile is not None else None
    if name and profile is not None:
        return f"{name}  ({profile.name})"
    return f"{control}  ({short(device)})"


def short(device: str, width: int = 14) -> str:
    """A port name cut to fit beside the bars ('nanoKONTROL2 (simulated)' -> 'nanoKONTROL2 (…')."""
    return device if len(device) <= width else device[: width - 1] + "…"


def _controls(app) -> None:
    engine = app.engine
    if engine is None or not engine.activity:
        return
    now = app.clock.now
    shown = 0
    for (device, control), (value, stamp) in reversed(engine.activity.items()):
        if now - stamp > RECENT or shown >= MAX_CONTROLS:
            break
        if shown == 0:
            imgui.separator()
        imgui.progress_bar(min(1.0, max(0.0, float(value))), BAR, f"{value:.2f}")
        imgui.same_line()
        imgui.text(LABELS(engine, device, control))
        shown += 1


def _targets(app) -> None:
    active = app.state.as_dict()
    if not active:
        return
    imgui.separator()
    items = sorted(active.items(), key=lambda kv: -abs(kv[1]))[:MAX_TARGETS]
    space = app.state.space
    for name, level in items:
        low, high = (space.control(name).low, space.control(name).high) if name in space.index else (0.0, 1.0)
        fraction = (level - low) / (high - low) if high > low else 0.0
        imgui.progress_bar(min(1.0, max(0.0, fraction)), BAR, f"{level:.2f}")
        imgui.same_line()
        imgui.text(name)
    if len(active) > MAX_TARGETS:
        imgui.text_colored(GREY, f"... and {len(active) - MAX_TARGETS} more")


def draw_help(app) -> None:
    width, height = app.surface.window_size
    imgui.set_next_window_pos(imgui.ImVec2(width * 0.5, height * 0.5), imgui.Cond_.always, imgui.ImVec2(0.5, 0.5))
    imgui.set_next_window_bg_alpha(0.85)
    imgui.begin("Keys and mouse", None, imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_saved_settings
                | imgui.WindowFlags_.no_collapse)
    if imgui.begin_table("keys", 2):
        for keys, what in app.keys.help_rows():
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text_colored(AMBER, keys)
            imgui.table_next_column()
            imgui.text(what)
        for keys, what in (("left drag", "orbit the camera"), ("wheel", "zoom"),
                           ("panel sliders", "play any control with the mouse"),
                           ("learn button", "MIDI learn: click, then move a control")):
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text_colored(AMBER, keys)
            imgui.table_next_column()
            imgui.text(what)
        imgui.end_table()
    imgui.end()
