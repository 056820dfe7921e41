"""Print the expression targets of the default head, measured on the solved mesh (cm, LOD 0).

Each row: the face state, the measurement (puppeteer/face/measures.py), the target and the value,
and whether it is met. Values are cm, but for the lips' thinning, a share of the rest height. The targets are what a viewer needs to read the face (issue 19, FACS and
the paper's Figures 13-16): a relaxed neutral whose upper lid covers the top of the iris, a brow
lowerer that really lowers the brows, a nose wrinkler that wrinkles the nose, fear told apart from
surprise, anger that glares at half strength. tests/test_expression_targets.py asserts every row,
so later work cannot lose one; docs/expressions.md quotes the table.

    PYTHONPATH=. python scripts/measure_expressions.py [--markdown]

Exit status 1 if a target is not met.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from functools import cache

from puppeteer.face import measures
from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.eyes import default_config
from puppeteer.face.rig import default_rig


@dataclass(frozen=True)
class Target:
    """``measurement`` of ``state`` (minus that of ``versus``, if given) within [low, high]."""

    state: str
    measurement: str
    low: float = float("-inf")
    high: float = float("inf")
    versus: str | None = None
    why: str = ""

    def bounds(self) -> str:
        if self.high == float("inf"):
            return f">= {self.low:g}"
        if self.low == float("-inf"):
            return f"<= {self.high:g}"
        return f"{self.low:g} .. {self.high:g}"


NEUTRAL = ""
TARGETS = (
    Target(NEUTRAL, "upper_lid_cover", 0.1, 0.2, why="the upper lid covers the top of the iris: no stare"),
    Target(NEUTRAL, "lower_lid_above_iris", 0.0, 0.1, why="the lower lid at or just above the iris' lower edge"),
    Target("au:AU4=1", "brow_inner_lowered", 0.5, why="inner brow heads down"),
    Target("au:AU4=1", "brow_inner_medial", 0.3, why="and drawn towards the nose, each"),
    Target("au:AU4=1", "glabella_relief", 0.1, why="vertical furrows between the brows"),
    Target("au:AU4=1", "nose_root_relief", 0.05, why="a horizontal crease at the nose root"),
    Target("au:AU9=1", "nose_bridge_relief", 0.05, why="creases across the nose bridge"),
    Target("au:AU9=1", "ala_raised", 0.3, why="the nostril wings raised"),
    Target("au:AU9=1", "infraorbital_raised", 0.05, why="the skin below the eye pushed up"),
    Target("au:AU10=1", "upper_lip_raised", 0.4, why="the upper lip's centre raised"),
    Target("au:AU10=1", "nasolabial_deepened", 0.1, why="the nasolabial fold deepened"),
    Target("au:AU5=1", "upper_lid_above_iris", 0.2, why="white above the iris"),
    Target("au:AU7=1", "lower_lid_raise", 0.15, why="the lower lid raised"),
    Target("au:AU7=1", "lower_lid_straightened", 0.1, why="and straightened (less sag below its chord)"),
    Target("au:AU20=1", "mouth_corner_lateral", 0.5, why="the mouth corners pulled sideways"),
    Target("au:AU20=1", "lip_thinning", 0.25, why="with the lips flattened: their red at the midline a quarter lower (share)"),
    Target("au:AU20=1", "upper_lip_thinning", 0.2, why="the upper lip's red thinner (share)"),
    Target("au:AU20=1", "lower_lip_thinning", 0.2, why="and the lower lip's (share)"),
    Target("au:AU20=1", "mouth_height", high=-0.4, versus=NEUTRAL,
           why="the mouth lower from vermilion border to border"),
    Target("au:AU20=1", "lips_pressed", 0.1, why="the lips pressed back onto the teeth, not pouting"),
    Target("au:AU20=0.5", "lip_thinning", 0.08, why="half the stretch, thinner lips already"),
    Target("expression:fear=1", "brow_inner_raised", 0.3, why="fear: brows raised"),
    Target("expression:fear=1", "brow_gap", high=-0.3, versus="expression:surprise=1",
           why="and drawn together, unlike surprise"),
    Target("expression:fear=1", "brow_arch", high=-0.08, versus="expression:surprise=1",
           why="and flattened: less arched than in surprise"),
    Target("expression:fear=1", "brow_arch", high=0.0, versus=NEUTRAL,
           why="no more arched than at rest (FACS: raised, drawn together and flattened)"),
    Target("expression:fear=1", "mouth_width", 0.6, versus="expression:surprise=1",
           why="lips stretched wide, unlike surprise"),
    Target("expression:fear=1", "lip_thinning", 0.15, versus="expression:surprise=1",
           why="and thin, unlike surprise (share)"),
    Target("expression:fear=0.5", "brow_gap", high=-0.3, versus="expression:surprise=0.5",
           why="fear at 0.5: brows drawn together, unlike surprise"),
    Target("expression:anger=0.5", "brow_inner_lowered", 0.5, why="anger at 0.5: the lowered brow"),
    Target("expression:anger=0.5", "upper_lid_cover", high=0.2, why="the lids not dropped: a glare"),
    Target("expression:anger=0.5", "lower_lid_raise", 0.1, why="the tensed lower lid"),
    Target("expression:anger=1", "brow_inner_lowered", 0.5, why="anger at 1"),
    Target("expression:anger=1", "upper_lid_cover", high=0.15, why="the glare: less lid over the iris than at rest"),
    Target("expression:anger=1", "lower_lid_raise", 0.15, why="the tensed lower lid"),
    Target("expression:anger=1", "upper_lip_raised", 0.2, why="a hint of the snarl (AU10)"),
    Target("expression:disgust=1", "ala_raised", 0.3, why="disgust: the wrinkled nose"),
    Target("expression:disgust=1", "nose_bridge_relief", 0.05, why="with creases"),
    Target("expression:disgust=1", "brow_inner_lowered", 0.4, why="and lowered brows"),
    Target("expression:disgust=1", "upper_lip_raised", 0.35, why="the raised upper lip"),
)


def state_of(spec: str) -> FaceState:
    """A FaceState from "name=level,name=level" (control, au:AUn or expression:name)."""
    state = FaceState(default_space())
    for item in filter(None, spec.split(",")):
        name, level = item.split("=")
        state.set(name, float(level))
    return state


class Measurer:
    """Solves each state once (with and without wrinkles) on the default rig and measures it."""

    def __init__(self) -> None:
        self.rig = default_rig(0)
        self.features = measures.features(self.rig.mesh, self.rig.normals(self.rig.mesh.vertices),
                                          default_config().iris_radius)
        self.of = cache(self._measure)

    def _measure(self, spec: str) -> dict[str, float]:
        state = state_of(spec)
        return measures.measure(self.features, self.rig.solve(state), self.rig.solve(state, wrinkles=False))

    def value(self, target: Target) -> float:
        value = self.of(target.state)[target.measurement]
        if target.versus is not None:
            value -= self.of(target.versus)[target.measurement]
        return value


def met(target: Target, value: float) -> bool:
    return target.low <= value <= target.high


def table(measurer: Measurer, markdown: bool) -> tuple[list[str], bool]:
    rows, ok = [], True
    for t in TARGETS:
        value = measurer.value(t)
        ok &= met(t, value)
        what = t.measurement + (f" minus {t.versus or 'neutral'}" if t.versus is not None else "")
        cells = [t.state or "neutral", what, t.bounds(), f"{value:.3f}", "yes" if met(t, value) else "NO", t.why]
        rows.append("| " + " | ".join(cells) + " |" if markdown else
                    f"{cells[0]:<22} {what:<44} {cells[2]:>12} {cells[3]:>8}  {cells[4]:<3}  {t.why}")
    head = ["| state | measurement (cm) | target | value | met | why |", "|---|---|---|---|---|---|"] if markdown \
        else [f"{'state':<22} {'measurement (cm)':<44} {'target':>12} {'value':>8}  met"]
    return head + rows, ok


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    args = parser.parse_args(argv)
    lines, ok = table(Measurer(), args.markdown)
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
