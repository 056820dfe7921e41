"""Regenerate configs/face/regions.txt, the paper's description file of the default head (2.1).

Run after changing configs/face/head.toml or the head builder; tests/test_head.py checks that
the committed file matches the mesh that is built.
"""

from puppeteer import resources
from puppeteer.face.head import build_head

if __name__ == "__main__":
    mesh = build_head(0)
    path = resources.config_path("face", "regions.txt")
    path.write_text("# Regions of the default head (level of detail 0), vertices ordered by region.\n"
                    "# Written by scripts/write_regions.py; checked by tests/test_head.py.\n"
                    + mesh.description(), encoding="utf-8")
    print(f"wrote {path}")
