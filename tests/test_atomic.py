"""facerender.atomic: unique temporary names, stale-temp cleaning, output folders that
are checked before work starts, and one writer per folder (the lock)."""

import os
import signal
import subprocess
import sys

import pytest

from facerender.atomic import LOCK_NAME, FolderLock, clean_stale, output_file, output_folder, temp_name
from facerender.errors import InputError


def test_temp_names_unique_and_cleaned(tmp_path):
    a, b = temp_name(tmp_path / "f.exr"), temp_name(tmp_path / "f.exr")
    assert a != b and a.name.startswith(".f.exr.") and a.name.endswith(".partial")
    a.write_bytes(b"x" * 10)
    (tmp_path / "sub").mkdir()
    stale = temp_name(tmp_path / "sub" / "g.png")
    stale.write_bytes(b"y")
    assert sorted(clean_stale(tmp_path)) == sorted([a, stale])
    assert not a.exists() and not stale.exists()


class TestOutputFolder:
    def test_made(self, tmp_path):
        assert output_folder(tmp_path / "a" / "b").is_dir()
        assert list((tmp_path / "a" / "b").iterdir()) == []  # the probe is gone

    def test_a_file(self, tmp_path):
        (tmp_path / "f").write_text("x")
        with pytest.raises(InputError, match=r"--out .*/f: is a file, not a folder"):
            output_folder(tmp_path / "f")
        with pytest.raises(InputError, match="a part of the path is a file"):
            output_folder(tmp_path / "f" / "sub")

    def test_read_only(self):
        # /sys is a read-only file system here even for root (a chmod'ed folder is not).
        with pytest.raises(InputError, match=r"^--out /sys/facerender-test: cannot be created: "):
            output_folder("/sys/facerender-test")

    @pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
    def test_read_only_folder(self, tmp_path):
        tmp_path.chmod(0o555)
        try:
            with pytest.raises(InputError, match="cannot be written: permission denied"):
                output_folder(tmp_path)
        finally:
            tmp_path.chmod(0o755)

    def test_file_is_a_folder(self, tmp_path):
        with pytest.raises(InputError, match="is a folder; name a file"):
            output_file(tmp_path)
        assert output_file(tmp_path / "new" / "a.obj") == tmp_path / "new" / "a.obj"


class TestFolderLock:
    def test_second_writer_refused_with_the_pid(self, tmp_path):
        with FolderLock(tmp_path):
            assert (tmp_path / LOCK_NAME).read_text().strip() == str(os.getpid())
            with pytest.raises(InputError, match=rf"in use by another facerender process \(PID {os.getpid()}\)"):
                FolderLock(tmp_path).acquire()
        assert not (tmp_path / LOCK_NAME).exists()
        with FolderLock(tmp_path):  # free again
            pass

    def test_killed_holder_frees_the_folder(self, tmp_path):
        code = ("import sys, time; from facerender.atomic import FolderLock; FolderLock(sys.argv[1]).acquire(); "
                "print('held', flush=True); time.sleep(60)")
        holder = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE, text=True)
        try:
            assert holder.stdout.readline().strip() == "held"
            with pytest.raises(InputError, match=rf"PID {holder.pid}"):
                FolderLock(tmp_path).acquire()
        finally:
            holder.send_signal(signal.SIGKILL)
            holder.wait()
        assert (tmp_path / LOCK_NAME).exists()  # left behind by kill -9 ...
        with FolderLock(tmp_path):  # ... and not stale: the kernel dropped the lock
            pass
        assert not (tmp_path / LOCK_NAME).exists()
