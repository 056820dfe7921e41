"""The file watcher: edits, atomic replaces (new inode) and vanishing files count as changes."""

import os

from puppeteer.app.reload import FileWatcher


class Clock:
    t = 0.0

    def __call__(self):
        return self.t


def test_changes_are_seen_once_and_only_after_the_interval(tmp_path):
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    a.write_text("x = 1\n")
    b.write_text("y = 1\n")
    clock = Clock()
    w = FileWatcher([a, b], interval=0.5, clock=clock)
    assert w.changed() == []
    a.write_text("x = 22\n")
    clock.t = 0.1
    assert w.changed() == []                  # within the interval: not even looked at
    clock.t = 1.0
    assert w.changed() == [a]
    clock.t = 2.0
    assert w.changed() == []


def test_atomic_replace_and_removal(tmp_path):
    a = tmp_path / "a.toml"
    a.write_text("x = 1\n")
    w = FileWatcher([a], interval=0.0)
    tmp = tmp_path / ".a.tmp"
    tmp.write_text("x = 1\n")                 # same size, new inode
    os.replace(tmp, a)
    assert w.changed(force=True) == [a]
    a.unlink()
    assert w.changed(force=True) == [a]
    a.write_text("x = 2\n")
    assert w.changed(force=True) == [a]


def test_touch_takes_the_apps_own_write_as_seen(tmp_path):
    a = tmp_path / "a.toml"
    a.write_text("x = 1\n")
    w = FileWatcher([a], interval=0.0)
    a.write_text("x = 123\n")
    w.touch(a)
    assert w.changed(force=True) == []
    w.watch([a, tmp_path / "new.toml"])
    assert set(w.paths) == {a, tmp_path / "new.toml"}
