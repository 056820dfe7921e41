"""scripts/soak_perf.py: perf's lines read into (time, thread, kind of code), and the code kinds."""

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "soak_perf.py"
spec = importlib.util.spec_from_file_location("soak_perf", SCRIPT)
soak_perf = importlib.util.module_from_spec(spec)
spec.loader.exec_module(soak_perf)

LINES = """\
      llvmpipe-0 11351 25466.313038:     7f39475aa970 [unknown] (/tmp/perf-10562.map)
         python3 11297 25466.303397:     7f39475aa970 _PyEval_EvalFrameDefault (/usr/lib/libpython3.11.so.1.0)
      llvmpipe-1 11352 25466.305407:  ffffffff8174cb95 __d_lookup_rcu+0x5 ([kernel.kallsyms])
         python3 11297 25466.306000:     7f0000000001 [unknown] (/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so)
         python3 11360 25466.307000:     7f0000000002 csr_matvecs_thunk (/site-packages/scipy/sparse/_sparsetools.so)
         python3 11360 25466.308000:     7f0000000003 llvm::SelectionDAG::Combine (/usr/lib/libLLVM-15.so.1)
not a sample line
"""


def test_samples_are_read_in_time_order_with_their_thread_and_kind_of_code():
    rows = soak_perf.parse(LINES)
    assert [r[0] for r in rows] == sorted(r[0] for r in rows) and len(rows) == 6
    assert rows[0] == (25466.303397, "python3:11297", "python")
    assert rows[1] == (25466.305407, "llvmpipe-1:11352", "kernel:__d_lookup_rcu")
    kinds = {r[0]: r[2] for r in rows}
    assert kinds[25466.313038] == "JIT"          # llvmpipe's compiled shaders
    assert kinds[25466.306] == "mesa"
    assert kinds[25466.307] == "numpy"
    assert kinds[25466.308] == "LLVM"            # a shader being compiled


def test_a_json_without_the_start_time_is_one_clear_line(tmp_path, capsys, monkeypatch):
    bad = tmp_path / "old.json"
    bad.write_text('{"over_50": []}')
    monkeypatch.setattr("sys.argv", ["soak_perf.py", str(bad), str(tmp_path / "none.perf")])
    monkeypatch.setattr(soak_perf.shutil, "which", lambda name: "/usr/bin/perf")
    assert soak_perf.main() == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "t0_monotonic" in err and "old.json" in err
