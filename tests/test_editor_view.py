"""The editor's view arithmetic: the sphere camera and the 3D cursor's rays (thesis 4.3)."""

import numpy as np
import pytest
from tolerances import BASIS_ATOL

from facerender.editor.view import SphereCamera, constant_depth_point, project, ray_distances, ray_line_parameter
from facerender.editor.workdirs import Workdirs
from facerender.errors import InputError


class TestSphereCamera:
    def test_front_camera_looks_along_plus_y(self):
        cam = SphereCamera(rho=3.0, target=(0.0, 0.0, -0.2))
        np.testing.assert_allclose(cam.position(), [0.0, -3.0, -0.2], atol=BASIS_ATOL)
        np.testing.assert_allclose(cam.forward(), [0.0, 1.0, 0.0], atol=BASIS_ATOL)
        np.testing.assert_allclose(cam.up(), [0.0, 0.0, 1.0], atol=BASIS_ATOL)

    @pytest.mark.parametrize("theta,phi", [(0, 0), (35, 20), (-120, -60), (90, 45), (179, 89)])
    def test_on_the_sphere_orthonormal_and_invertible(self, theta, phi):
        cam = SphereCamera(rho=2.5, theta=theta, phi=phi, target=(0.1, 0.2, -0.3))
        assert np.linalg.norm(cam.position() - np.asarray(cam.target)) == pytest.approx(2.5)
        assert abs(cam.forward() @ cam.up()) < BASIS_ATOL
        back = SphereCamera.looking(cam.position(), cam.target)
        assert (back.rho, back.theta, back.phi) == pytest.approx((2.5, theta, phi))

    def test_theta_90_is_the_faces_left(self):
        assert SphereCamera(rho=1.0, theta=90.0).position()[0] == pytest.approx(1.0)

    @pytest.mark.parametrize("rho", [0.0, -1.0, np.nan])
    def test_bad_rho(self, rho):
        with pytest.raises(ValueError):
            SphereCamera(rho=rho)


class TestRays:
    def test_distance_ignores_depth(self):
        pts = np.array([[0.1, 5.0, 0.0], [0.2, 0.5, 0.0], [0.0, -1.0, 0.0]])
        d = ray_distances([0, -3, 0], [0, 1, 0], pts)
        np.testing.assert_allclose(d[:2], [0.1, 0.2])
        assert d[2] == pytest.approx(0.0)  # on the ray, in front of the camera

    def test_points_behind_the_camera_are_never_picked(self):
        assert ray_distances([0, 0, 0], [0, 1, 0], np.array([[0.0, -1.0, 0.0]]))[0] == np.inf

    def test_constant_depth(self):
        p = np.array([0.2, 0.1, 0.3])
        f = np.array([0.3, 1.0, -0.2])
        o = np.array([0.0, -3.0, 0.0])
        for d in ([0.1, 1, 0.05], [-0.2, 1, 0.3]):
            q = constant_depth_point(p, f, o, d)
            assert (q - p) @ f == pytest.approx(0.0, abs=1e-12)  # the view depth is held
            assert np.linalg.norm(np.cross(q - o, d)) == pytest.approx(0.0, abs=1e-12)  # on the ray

    def test_ray_line_parameter(self):
        # A line along +z through the origin; a ray aimed at (0, 0, 0.3) from the front.
        s = ray_line_parameter([0, 0, 0], [0, 0, 2], [0, -3, 0], [0, 3, 0.3])
        assert s == pytest.approx(0.3)

    def test_project_centre(self):
        xy = project(np.array([0.0, 0.0, 0.0]), [0, -3, 0], [0, 1, 0], [0, 0, 1], 40.0, 800, 600)
        np.testing.assert_allclose(xy, [400, 300])
        left = project(np.array([0.1, 0.0, 0.0]), [0, -3, 0], [0, 1, 0], [0, 0, 1], 40.0, 800, 600)
        assert left[0] > 400  # the face's left is on the viewer's right


class TestWorkdirs:
    def test_inside_and_outside(self, tmp_path):
        (tmp_path / "in").mkdir()
        w = Workdirs([tmp_path / "in"])
        assert w.resolve("a.scr", suffix=".scr") == (tmp_path / "in" / "a.scr").resolve()
        for bad in ("../a.scr", str(tmp_path / "a.scr"), "/etc/passwd.scr", "", "a.txt"):
            with pytest.raises(InputError):
                w.resolve(bad, suffix=".scr")

    def test_symlink_out_is_refused(self, tmp_path):
        (tmp_path / "in").mkdir()
        (tmp_path / "secret.spl").write_text("x")
        (tmp_path / "in" / "link.spl").symlink_to(tmp_path / "secret.spl")
        with pytest.raises(InputError, match="outside"):
            Workdirs([tmp_path / "in"]).resolve("link.spl", suffix=".spl", must_exist=True)

    def test_missing_file_and_folder(self, tmp_path):
        w = Workdirs([tmp_path])
        with pytest.raises(InputError, match="no such file"):
            w.resolve("nope.scr", suffix=".scr", must_exist=True)
        with pytest.raises(InputError, match="folder does not exist"):
            w.resolve("sub/nope.scr", suffix=".scr")
        with pytest.raises(InputError, match="not an existing folder"):
            Workdirs([tmp_path / "missing"])
