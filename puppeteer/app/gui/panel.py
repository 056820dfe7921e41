"""The control panel: a slider for every face control and every expression, each with a learn
button, so the face can be played with the mouse alone and bound to a controller in two moves.

A slider writes the face state directly; the mapping engine notices the change and takes over
again by each binding's soft-takeover mode, so the fader and the mouse never fight. "learn"
arms MIDI learn (``Learner``) for that target: the next control that clearly moves is written
into the show's learn file and plays at once. When a take is playing, a transport bar sits on
top (start, play/pause, end, position, loop, reverse, speed) driving the take's ``Transport``
on the loop's clock.
"""

from __future__ import annotations

from imgui_bundle import imgui

from puppeteer.app.gui.overlay import AMBER, GREY

WIDTH = 440.0
GROUPS = (("vector", "Muscles"), ("lips", "Mouth"), ("jaw", "Mouth"), ("gaze", "Eyes"),
          ("eyelid", "Eyes"), ("sphincter", "Eyes"), ("blink", "Eyes"))


def groups(space) -> list[tuple[str, list]]:
    """Controls grouped for the panel, in the control space's order within a group."""
    titles = dict(GROUPS)
    out: dict[str, list] = {}
    for control in space.controls:
        out.setdefault(titles.get(control.kind, "Other"), []).append(control)
    return list(out.items())


def panel_width(window_width: float) -> float:
    """The panel's width: 440 px, at most 45% of the window (the face stays in view)."""
    return min(WIDTH, 0.45 * window_width)


def draw_panel(app) -> None:
    width, height = app.surface.window_size
    panel = panel_width(width)
    imgui.set_next_window_pos(imgui.ImVec2(width - panel - 10.0, 10.0), imgui.Cond_.always)
    imgui.set_next_window_size(imgui.ImVec2(panel, height - 20.0), imgui.Cond_.always)
    imgui.set_next_window_bg_alpha(0.8)
    imgui.begin("Controls", None, imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_collapse
                | imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize)
    if app.transport is not None:
        _transport(app, panel)
    if imgui.button("Neutral"):
        app.act("neutral")
    for name in app.preset_names():
        imgui.same_line()
        if imgui.button(name):
            app.act(f"preset:{name}")
    learner = app.learner
    armed = learner.armed_for[0] if learner is not None and learner.armed else None
    state = app.state
    for title, controls in groups(state.space):
        if imgui.collapsing_header(title, imgui.TreeNodeFlags_.default_open):
            for control in controls:
                _slider(app, control.name, control.low, control.high, armed, panel)
    expressions = state.space.expressions
    if expressions and imgui.collapsing_header("Expressions", imgui.TreeNodeFlags_.default_open):
        for name in expressions:
            _slider(app, f"expression:{name}", 0.0, 1.0, armed, panel, label=name)
    aus = state.space.action_units
    if aus and imgui.collapsing_header("Action units"):
        for name in aus:
            _slider(app, f"au:{name}", 0.0, 1.0, armed, panel, label=name)
    imgui.end()


def _slider(app, target: str, low: float, high: float, armed: str | None, width: float,
            label: str | None = None) -> None:
    imgui.push_id(target)
    if armed == target:
        imgui.push_style_color(imgui.Col_.button, AMBER)
        pressed = imgui.small_button("move!")
        imgui.pop_style_color()
        if pressed:
            app.cancel_learn()
    elif imgui.small_button("learn"):
        app.act(f"learn:{target}", "panel")
    imgui.same_line()
    imgui.set_next_item_width(width * 0.36)
    value = app.state.get(target)
    changed, value = imgui.slider_float("##v", value, low, high, "%.2f")
    if changed:
        app.set_from_panel(target, value)
    if imgui.is_item_activated():
        app.selected = target
    imgui.same_line()
    imgui.text(label or target)
    imgui.pop_id()


SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0)


def _transport(app, width: float) -> None:
    """The playing take's transport (``puppeteer.takes.transport``): start / play-pause / end,
    the position slider, loop, reverse and the speed. The buttons fire the same actions as the
    keys, so the panel, keys and controllers share one transport."""
    transport, now = app.transport, app.loop.time
    imgui.text_colored(AMBER, f"Take  {app.take_name}")
    if imgui.button("|<"):
        app.act("goto:start", "panel")
    imgui.same_line()
    if imgui.button("Pause" if transport.playing else "Play "):
        app.act("play", "panel")
    imgui.same_line()
    if imgui.button(">|"):
        app.act("goto:end", "panel")
    imgui.same_line()
    imgui.set_next_item_width(-1.0)
    position = transport.position(now)
    changed, position = imgui.slider_float("##pos", position, 0.0, max(transport.duration, 1e-3),
                                           f"%.1f / {transport.duration:.1f} s")
    if changed:
        transport.seek(position, now)
    changed, _ = imgui.checkbox("loop", transport.loop)
    if changed:
        app.act("loop", "panel")
    imgui.same_line()
    changed, _ = imgui.checkbox("reverse", transport.speed < 0)
    if changed:
        app.act("speed:reverse", "panel")
    imgui.text_colored(GREY, "speed")
    sign = -1.0 if transport.speed < 0 else 1.0
    for speed in SPEEDS:
        imgui.same_line()
        if imgui.radio_button(f"{speed:g}x", abs(abs(transport.speed) - speed) < 1e-9):
            transport.set_speed(sign * speed, now)
    imgui.separator()
