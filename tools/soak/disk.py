"""The disk a soak's take is written to, and a way to fill it up mid-show.

Two kinds, chosen by ``take_disk(folder, kind)``:

- ``tmpfs``: a small tmpfs mounted on the take folder (needs root, as in the CI container). Filling
  it means remounting it with its size set to what it holds now, so the next write gets the real
  ``ENOSPC`` from the kernel, exactly what a full disk gives; freeing it remounts it large again.
  The soak runs in a private mount namespace (``private_mounts``), so the mount is gone with the
  process however it ends.
- ``hook``: a plain folder, and the take writer's ``opener`` wraps the file so that ``write``
  raises ``OSError(ENOSPC)`` while the disk is "full" (the fault hook the writer was built with:
  ``TakeWriter(opener=...)``). Used where mounting is not allowed.

Mounting calls ``mount(2)`` through ctypes rather than running the ``mount`` program: forking
and running a program from the soak's 250 MB process at real-time priority stalled the render
thread for 70-120 ms at the disk-full fault; the system call takes microseconds and releases the
interpreter lock while it runs.

``RLIMIT_FSIZE`` is not used: it is process-wide, so it would cut every file the soak writes,
not just the take, and it raises SIGXFSZ.
"""

from __future__ import annotations

import ctypes
import errno
import os
import threading
from pathlib import Path

CLONE_NEWNS = 0x00020000
MS_REMOUNT = 32                 # <sys/mount.h>
MS_REC = 16384
MS_PRIVATE = 1 << 18
MNT_DETACH = 2
TMPFS_SIZE = 1 << 30            # bytes; a 10-minute take is about 150 MB


def private_mounts() -> bool:
    """Move this process into a mount namespace of its own whose mounts do not propagate back,
    so a tmpfs it mounts disappears with it. Must run before any thread starts; False when not
    allowed (not root, no unshare)."""
    if os.geteuid() != 0:
        return False
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.unshare(CLONE_NEWNS) != 0:
        return False
    return libc.mount(None, b"/", None, MS_REC | MS_PRIVATE, None) == 0


def _mount(target: Path, options: str, flags: int = 0) -> None:
    """``mount -t tmpfs -o OPTIONS tmpfs TARGET`` as one system call (see the module's docstring)."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.mount(b"tmpfs", os.fsencode(target), b"tmpfs", flags, options.encode()) != 0:
        code = ctypes.get_errno()
        raise OSError(code, f"mount failed: {os.strerror(code)}")


class TmpfsDisk:
    """A tmpfs on ``folder`` that can be made full and free again."""

    kind = "tmpfs"

    def __init__(self, folder: Path, size: int = TMPFS_SIZE) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.size = size
        self.full = False
        self._mount(f"size={size}")
        self.mounted = True

    def _mount(self, options: str, remount: bool = False) -> None:
        _mount(self.folder, options, MS_REMOUNT if remount else 0)

    def used(self) -> int:
        st = os.statvfs(self.folder)
        return (st.f_blocks - st.f_bfree) * st.f_frsize

    def fill(self) -> None:
        """Make the disk full: its size becomes what it holds (retried while the take grows)."""
        for _ in range(20):
            try:
                self._mount(f"size={self.used() + 4096}", remount=True)
                self.full = True
                return
            except OSError:
                continue          # the take grew between statvfs and the remount
        raise OSError("could not shrink the tmpfs to its contents")

    def free(self) -> None:
        self._mount(f"size={self.size}", remount=True)
        self.full = False

    def recorder_options(self) -> dict:
        return {}

    def close(self) -> None:
        if self.mounted:
            ctypes.CDLL(None, use_errno=True).umount2(os.fsencode(self.folder), MNT_DETACH)
            self.mounted = False


class _FullableFile:
    """A take file whose writes fail with ENOSPC while its disk says it is full."""

    def __init__(self, file, disk: "HookDisk") -> None:
        self._file, self._disk = file, disk

    def write(self, data) -> int:
        if self._disk.full:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return self._file.write(data)

    def fileno(self) -> int:
        return self._file.fileno()

    def close(self) -> None:
        self._file.close()


class HookDisk:
    """A plain folder; the take writer's opener injects ENOSPC while ``full``."""

    kind = "hook"

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.full = False
        self._lock = threading.Lock()

    def fill(self) -> None:
        self.full = True

    def free(self) -> None:
        self.full = False

    def opener(self, path: Path):
        from puppeteer.takes.writer import open_take_file
        return _FullableFile(open_take_file(path), self)

    def recorder_options(self) -> dict:
        return {"opener": self.opener}

    def close(self) -> None:
        pass


def take_disk(folder: Path, kind: str = "auto", namespaced: bool = False):
    """``tmpfs`` (only in a private mount namespace), ``hook``, or ``auto`` (tmpfs if possible)."""
    if kind not in ("auto", "tmpfs", "hook"):
        from puppeteer.errors import unknown_name
        raise unknown_name("take disk", kind, ("auto", "tmpfs", "hook"))
    if kind == "hook" or (kind == "auto" and not namespaced):
        return HookDisk(folder)
    try:
        return TmpfsDisk(folder)
    except OSError:
        if kind == "tmpfs":
            raise
        return HookDisk(folder)
