"""Independent readers for the exchange tests: usd-core's UsdSkel for USD, pygltflib and
numpy for glTF (accessors, sparse accessors, morph targets, animation samplers)."""

from __future__ import annotations

import base64

import numpy as np


# -- USD ------------------------------------------------------------------------------
def usd_stage(path, motion="exact"):
    from pxr import Usd

    stage = Usd.Stage.Open(str(path))
    stage.GetPrimAtPath("/Face").GetVariantSets().GetVariantSet("motion").SetVariantSelection(motion)
    return stage


def usd_points(stage, part, time=None):
    """(N, 3) float64: a mesh's authored points at ``time`` (None: the default)."""
    from pxr import Usd, UsdGeom

    attr = UsdGeom.Mesh(stage.GetPrimAtPath(f"/Face/{part}")).GetPointsAttr()
    return np.array(attr.Get(Usd.TimeCode.Default() if time is None else time), np.float64)


def usdskel_points(stage, part, time=None):
    """(N, 3) float64: the points UsdSkel deforms with the skeleton's animation weights
    (stage opened with motion="blendshapes")."""
    from pxr import Usd, UsdSkel, Vt

    t = Usd.TimeCode.Default() if time is None else Usd.TimeCode(time)
    cache = UsdSkel.Cache()
    cache.Populate(UsdSkel.Root(stage.GetPrimAtPath("/Face")), Usd.TraverseInstanceProxies())
    mesh = stage.GetPrimAtPath(f"/Face/{part}")
    skinning = cache.GetSkinningQuery(mesh)
    skel = cache.GetSkelQuery(UsdSkel.BindingAPI(mesh).GetInheritedSkeleton())
    weights = skel.GetAnimQuery().ComputeBlendShapeWeights(t)
    weights = skinning.GetBlendShapeMapper().Remap(weights)
    query = UsdSkel.BlendShapeQuery(UsdSkel.BindingAPI(mesh))
    sub, shape_index, sub_index = query.ComputeSubShapeWeights(weights)
    points = Vt.Vec3fArray.FromNumpy(usd_points(stage, part).astype(np.float32))
    assert query.ComputeDeformedPoints(sub, shape_index, sub_index, query.ComputeBlendShapePointIndices(),
                                       query.ComputeSubShapePointOffsets(), points)
    return np.array(points, np.float64)


# -- glTF -----------------------------------------------------------------------------
_DTYPE = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


class Gltf:
    """A loaded .gltf/.glb with numpy accessors."""

    def __init__(self, path):
        import warnings

        import pygltflib

        with warnings.catch_warnings():  # dataclasses_json: an image in a bufferView has no uri
            warnings.simplefilter("ignore", RuntimeWarning)
            self.doc = pygltflib.GLTF2().load(str(path))
        blob = self.doc.binary_blob()
        if blob is None:
            uri = self.doc.buffers[0].uri
            blob = base64.b64decode(uri.split(",", 1)[1])
        self.blob = blob

    def _view(self, index, dtype, count, width, offset=0):
        view = self.doc.bufferViews[index]
        start = (view.byteOffset or 0) + offset
        return np.frombuffer(self.blob, dtype, count * width, start).reshape(count, width)

    def accessor(self, index) -> np.ndarray:
        acc = self.doc.accessors[index]
        width, dtype = _WIDTH[acc.type], _DTYPE[acc.componentType]
        if acc.bufferView is not None:
            out = self._view(acc.bufferView, dtype, acc.count, width, acc.byteOffset or 0).astype(np.float64)
        else:
            out = np.zeros((acc.count, width))
        if acc.sparse is not None:
            s = acc.sparse
            idx = self._view(s.indices.bufferView, _DTYPE[s.indices.componentType], s.count, 1,
                             s.indices.byteOffset or 0)[:, 0]
            out[idx] = self._view(s.values.bufferView, dtype, s.count, width, s.values.byteOffset or 0)
        return out

    def mesh(self, name):
        return next(m for m in self.doc.meshes if m.name == name)

    def node(self, name):
        return next(i for i, n in enumerate(self.doc.nodes) if n.name == name)

    def morphed(self, name, weights) -> np.ndarray:
        """(N, 3): POSITION plus the morph targets' deltas times ``weights``."""
        prim = self.mesh(name).primitives[0]
        p = self.accessor(prim.attributes.POSITION)
        for w, target in zip(weights, prim.targets or []):
            if w:
                p = p + w * self.accessor(target["POSITION"])
        return p

    def sampler(self, name):
        """(times (T,), weights (T, M)) of the animation channel of node ``name``."""
        node = self.node(name)
        anim = self.doc.animations[0]
        channel = next(c for c in anim.channels if c.target.node == node)
        s = anim.samplers[channel.sampler]
        times = self.accessor(s.input)[:, 0]
        return times, self.accessor(s.output).reshape(len(times), -1)
