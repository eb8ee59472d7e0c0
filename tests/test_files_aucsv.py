"""OpenFace 2.x and py-feat CSV files read as AU tracks (values checked where read)."""

import math

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.aucsv import read_au_csv

OPENFACE_HEAD = "frame, face_id, timestamp, confidence, success, AU01_r, AU12_r, AU45_r, AU01_c, AU12_c, AU28_c"


def openface(tmp_path, rows, head=OPENFACE_HEAD, name="of.csv"):
    path = tmp_path / name
    path.write_text("\n".join([head] + rows) + "\n")
    return path


class TestOpenFace:
    def test_reads_times_intensities_confidence(self, tmp_path):
        path = openface(tmp_path, ["1, 0, 0.000, 0.98, 1, 0.5, 1.25, 0, 1, 1, 0",
                                   "2, 0, 0.033, 0.97, 1, 0.0, 2.50, 3, 0, 1, 1",
                                   "3, 0, 0.067, 0.10, 0, 0.0, 0.00, 0, 0, 0, 0"])
        track = read_au_csv(path)
        assert track.tool == "OpenFace"
        assert np.allclose(track.times, [0.0, 0.033, 0.067])
        assert set(track.intensities) == {1, 12, 45}
        assert np.allclose(track.intensities[12], [1.25, 2.5, 0.0])
        assert track.success.tolist() == [True, True, False]
        assert track.presence_only == (28,)
        assert track.lines.tolist() == [2, 3, 4]

    def test_a_second_face_keeps_the_surer_row(self, tmp_path):
        path = openface(tmp_path, ["1, 0, 0.0, 0.90, 1, 0, 1, 0, 0, 0, 0",
                                   "1, 1, 0.0, 0.95, 1, 0, 4, 0, 0, 0, 0"])
        track = read_au_csv(path)
        assert track.other_faces == 1 and track.intensities[12].tolist() == [4.0]

    @pytest.mark.parametrize("row, message", [
        ("1, 0, 0.0, 0.9, 1, 0, 7.5, 0, 0, 0, 0", "AU12 intensity must be in \\[0, 5\\], got 7.5"),
        ("1, 0, 0.0, 1.7, 1, 0, 1, 0, 0, 0, 0", "confidence must be in \\[0, 1\\]"),
        ("1, 0, 0.0, 0.9, 1, x, 1, 0, 0, 0, 0", "expected a number for AU01, got 'x'"),
        ("1, 0, nan, 0.9, 1, 0, 1, 0, 0, 0, 0", "expected a finite number for timestamp"),
        ("1, 0, 0.0, 0.9, 1, 0, inf, 0, 0, 0, 0", "finite number for AU12"),
    ])
    def test_bad_values_name_the_line(self, tmp_path, row, message):
        path = openface(tmp_path, ["1, 0, 0.0, 0.9, 1, 0, 1, 0, 0, 0, 0", row])
        with pytest.raises(InputError, match=message) as err:
            read_au_csv(path)
        assert err.value.path == path and err.value.line == 3

    def test_times_must_rise(self, tmp_path):
        path = openface(tmp_path, ["1, 0, 0.5, 0.9, 1, 0, 1, 0, 0, 0, 0", "2, 0, 0.1, 0.9, 1, 0, 1, 0, 0, 0, 0"])
        with pytest.raises(InputError, match="rising times") as err:
            read_au_csv(path)
        assert err.value.line == 3

    def test_not_a_track(self, tmp_path):
        with pytest.raises(InputError, match="OpenFace 2.x header") as err:
            read_au_csv(openface(tmp_path, ["1, 2"], head="a, b"))
        assert err.value.line == 1
        with pytest.raises(InputError, match="not found"):
            read_au_csv(tmp_path / "missing.csv")
        with pytest.raises(InputError, match="no rows"):
            read_au_csv(openface(tmp_path, []))


class TestPyFeat:
    HEAD = "frame,FaceRectX,FaceRectY,FaceRectWidth,FaceRectHeight,FaceScore,AU01,AU12,AU43,input,approx_time"

    def test_reads_frames_with_the_video_rate(self, tmp_path):
        path = openface(tmp_path, ["0,1,1,5,5,0.99,0.1,0.2,0.0,v.mp4,00:00",
                                   "1,1,1,5,5,0.98,0.1,0.6,0.0,v.mp4,00:00",
                                   "2,,,,,,,,,v.mp4,00:00"], head=self.HEAD, name="feat.csv")
        track = read_au_csv(path, source_fps=25.0)
        assert track.tool == "py-feat"
        assert np.allclose(track.times, [0.0, 0.04, 0.08])
        # py-feat's [0, 1] read as a fraction of the 0-5 scale
        assert np.allclose(track.intensities[12][:2], [1.0, 3.0]) and math.isnan(track.intensities[12][2])
        assert track.success.tolist() == [True, True, False] and track.confidence[2] == 0.0

    def test_needs_the_frame_rate(self, tmp_path):
        path = openface(tmp_path, ["0,1,1,5,5,0.99,0.1,0.2,0.0,v.mp4,00:00"], head=self.HEAD)
        with pytest.raises(InputError, match="--source-fps"):
            read_au_csv(path)
