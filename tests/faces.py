"""Faces the tests make besides the default one."""

from facerender.face import Face

#: The parts that continue the skin past the mask's border (the head issue's).
HEAD_PARTS = ("head", "ear_l", "ear_r")


def mask_alone(face: Face) -> Face:
    """``face`` without its head and ears: the mask's border a silhouette again, where a
    test measures the face by its outline (a framing box, a backlit rim)."""
    return Face(face.rig, face.density, [p for p in face.parts if p.name not in HEAD_PARTS])
