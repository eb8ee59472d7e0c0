"""Write an :class:`~.asset.Asset` as USD (.usda, .usdc or .usdz) with usd-core.

The stage (OpenUSD: UsdGeom, UsdSkel, UsdShade with UsdPreviewSurface)::

    /Face                 SkelRoot, the default prim; variant set "motion"
        Skel              Skeleton (one joint, "root", at the identity: blendshapes only)
        Anim              SkelAnimation: every blendshape's weight, per frame
        <part>            Mesh per part: points, normals, primvars:st, material binding,
            <AU12L>       BlendShape per zipper that moves the part: offsets at full
                          length, inbetweens "A".."D" at 15/30/55/85 % (sparse: pointIndices)
        Looks/<material>  Material with a UsdPreviewSurface (and UsdUVTextures)

The variant set ``motion`` says how the face moves, so no viewer deforms it twice:

- ``exact`` (the default): each moving part's points and normals are time samples of the
  true rig, one a frame (or the still pose); the meshes are not bound to the skeleton.
- ``blendshapes``: the points are the rest face, the meshes are bound to ``Skel`` and the
  animation's weights (a zipper's length / zipmax) drive the blendshapes.

Axes are the mask's (``upAxis = Z``, x the face's left, the face looking along -y) and
``metersPerUnit`` is :data:`~.asset.METERS_PER_UNIT`; ``st`` is (u, 1 - v), as USD puts
t = 0 at the image's bottom row.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..atomic import as_write_error
from ..errors import InputError
from .asset import METERS_PER_UNIT, Asset, Material
from .textures import write_png

__all__ = ["USD_SUFFIXES", "ROOT", "MOTION_VARIANTS", "write_usd"]

USD_SUFFIXES = (".usda", ".usdc", ".usdz")
ROOT = "/Face"
MOTION_VARIANTS = ("exact", "blendshapes")


def _vec3(a):
    from pxr import Vt

    return Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(a, dtype=np.float32))


def _material(stage, mat: Material, textures: dict):
    """A Material prim with a UsdPreviewSurface; ``textures`` maps a role to a file path."""
    from pxr import Gf, Sdf, UsdShade

    path = Sdf.Path(f"{ROOT}/Looks/{mat.name}")
    material = UsdShade.Material.Define(stage, path)
    surface = UsdShade.Shader.Define(stage, path.AppendChild("surface"))
    surface.CreateIdAttr("UsdPreviewSurface")
    surface.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(float(mat.roughness))
    surface.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.0)
    material.CreateSurfaceOutput().ConnectToSource(surface.ConnectableAPI(), "surface")
    diffuse = surface.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f)
    if not textures:
        diffuse.Set(Gf.Vec3f(*mat.base_color))
        return material
    st_name = material.CreateInput("frame:stPrimvarName", Sdf.ValueTypeNames.String)
    st_name.Set("st")
    reader = UsdShade.Shader.Define(stage, path.AppendChild("st_reader"))
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.String).ConnectToSource(st_name)
    st_out = reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)

    def texture(role, file, color_space, scale, bias=None):
        tex = UsdShade.Shader.Define(stage, path.AppendChild(f"{role}_texture"))
        tex.CreateIdAttr("UsdUVTexture")
        tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(file)
        tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(st_out)
        tex.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set(color_space)
        tex.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set("clamp")
        tex.CreateInput("wrapT", Sdf.ValueTypeNames.Token).Set("clamp")
        tex.CreateInput("scale", Sdf.ValueTypeNames.Float4).Set(Gf.Vec4f(*scale))
        if bias is not None:
            tex.CreateInput("bias", Sdf.ValueTypeNames.Float4).Set(Gf.Vec4f(*bias))
        return tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)

    if "base" in textures:
        diffuse.ConnectToSource(texture("base", textures["base"], "sRGB", (*mat.base_color, 1.0)))
    else:
        diffuse.Set(Gf.Vec3f(*mat.base_color))
    if "normal" in textures:
        normal = surface.CreateInput("normal", Sdf.ValueTypeNames.Normal3f)
        normal.ConnectToSource(texture("normal", textures["normal"], "raw", (2.0, 2.0, 2.0, 1.0),
                                       (-1.0, -1.0, -1.0, 0.0)))
    return material


def _write_textures(asset: Asset, folder: Path, relative: str) -> dict:
    """PNG files for every texture; {material: {role: relative path}}."""
    out: dict = {}
    for mat in asset.materials.values():
        for role, img in (("base", mat.base_color_texture), ("normal", mat.normal_texture)):
            if img is None:
                continue
            name = f"{mat.name}_{role}.png"
            write_png(folder / name, img)
            out.setdefault(mat.name, {})[role] = f"./{relative}/{name}"
    return out


def _part_mesh(stage, part, shapes, material):
    from pxr import Sdf, UsdGeom, UsdShade, UsdSkel, Vt

    mesh = UsdGeom.Mesh.Define(stage, f"{ROOT}/{part.name}")
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(part.faces), 3, np.int32)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(part.faces.reshape(-1)))
    mesh.CreateSubdivisionSchemeAttr("none")
    mesh.CreateOrientationAttr("rightHanded")
    lo, hi = part.positions.min(axis=0), part.positions.max(axis=0)
    mesh.CreateExtentAttr(_vec3(np.stack([lo, hi])))
    st = np.column_stack([part.uv[:, 0], 1.0 - part.uv[:, 1]]).astype(np.float32)
    primvar = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                     UsdGeom.Tokens.vertex)
    primvar.Set(Vt.Vec2fArray.FromNumpy(st))
    mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim()).Bind(material)
    if shapes:
        binding = UsdSkel.BindingAPI.Apply(mesh.GetPrim())
        binding.CreateBlendShapesAttr([b.name for b in shapes])
        targets = binding.CreateBlendShapeTargetsRel()
        binding.CreateJointIndicesPrimvar(constant=True, elementSize=1).Set(Vt.IntArray([0]))
        binding.CreateJointWeightsPrimvar(constant=True, elementSize=1).Set(Vt.FloatArray([1.0]))
        for b in shapes:
            shape = UsdSkel.BlendShape.Define(stage, mesh.GetPath().AppendChild(b.name))
            full = len(b.weights) - 1
            shape.CreateOffsetsAttr(_vec3(b.offsets[full]))
            shape.CreateNormalOffsetsAttr(_vec3(b.normal_offsets[full]))
            shape.CreatePointIndicesAttr(Vt.IntArray.FromNumpy(b.indices))
            for name, weight, i in b.inbetweens:
                inbetween = shape.CreateInbetween(name)
                inbetween.SetWeight(float(weight))
                inbetween.SetOffsets(_vec3(b.offsets[i]))
                inbetween.SetNormalOffsets(_vec3(b.normal_offsets[i]))
            targets.AddTarget(shape.GetPath())
    return mesh


def _author(stage, asset: Asset, texture_paths: dict) -> None:
    from pxr import Gf, Sdf, UsdGeom, UsdSkel, Vt

    anim = asset.animation
    stage.SetMetadata("comment", asset.comment or "facerender export")
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, METERS_PER_UNIT)
    if anim is not None:
        stage.SetStartTimeCode(0)
        stage.SetEndTimeCode(max(anim.num_frames - 1, 0))
        stage.SetTimeCodesPerSecond(anim.fps)
        stage.SetFramesPerSecond(anim.fps)
    root = UsdSkel.Root.Define(stage, ROOT)
    stage.SetDefaultPrim(root.GetPrim())
    UsdGeom.Scope.Define(stage, f"{ROOT}/Looks")
    materials = {name: _material(stage, mat, texture_paths.get(name, {})) for name, mat in asset.materials.items()}

    skel = UsdSkel.Skeleton.Define(stage, f"{ROOT}/Skel")
    skel.CreateJointsAttr(["root"])
    identity = Vt.Matrix4dArray([Gf.Matrix4d(1.0)])
    skel.CreateBindTransformsAttr(identity)
    skel.CreateRestTransformsAttr(identity)
    names = [b.name for b in asset.blendshapes]
    skel_anim = UsdSkel.Animation.Define(stage, f"{ROOT}/Anim")
    skel_anim.CreateBlendShapesAttr(list(dict.fromkeys(names)))
    order = list(dict.fromkeys(names))
    weights_attr = skel_anim.CreateBlendShapeWeightsAttr()
    if anim is not None:
        for k in range(anim.num_frames):
            w = [float(anim.weights[n][k]) if n in anim.weights else 0.0 for n in order]
            weights_attr.Set(Vt.FloatArray(w), k)
    else:
        weights_attr.Set(Vt.FloatArray([float(asset.pose_weights.get(n, 0.0)) for n in order]))
    UsdSkel.BindingAPI.Apply(skel.GetPrim()).CreateAnimationSourceRel().SetTargets([skel_anim.GetPath()])

    meshes = {p.name: _part_mesh(stage, p, asset.shapes_of(p.name), materials[p.material]) for p in asset.parts}
    binding = UsdSkel.BindingAPI.Apply(root.GetPrim())
    vset = root.GetPrim().GetVariantSets().AddVariantSet("motion")
    for variant in MOTION_VARIANTS:
        vset.AddVariant(variant)
        vset.SetVariantSelection(variant)
        with vset.GetVariantEditContext():
            if variant == "blendshapes":
                binding.CreateSkeletonRel().SetTargets([skel.GetPath()])
            for part in asset.parts:
                mesh = meshes[part.name]
                points, normals = mesh.CreatePointsAttr(), mesh.CreateNormalsAttr()
                if variant == "exact" and anim is not None and part.name in anim.points:
                    for k in range(anim.num_frames):
                        points.Set(_vec3(anim.points[part.name][k]), k)
                        normals.Set(_vec3(anim.normals[part.name][k]), k)
                elif variant == "exact" and part.name in asset.pose_points:
                    points.Set(_vec3(asset.pose_points[part.name]))
                    normals.Set(_vec3(asset.pose_normals[part.name]))
                else:
                    points.Set(_vec3(part.positions))
                    normals.Set(_vec3(part.normals))
    vset.SetVariantSelection("exact")


def write_usd(path, asset: Asset) -> Path:
    """Write ``asset`` as .usda, .usdc or .usdz (by the suffix); atomically.

    Textures go beside a .usda / .usdc file in ``<stem>_textures/`` and inside a .usdz.
    usd-core picks a layer's format by its suffix, so the layer is written under its own
    name in a hidden temporary folder beside the target and renamed over it (the rename
    is the atomic step, as in :mod:`facerender.atomic`).

    Returns
    -------
    Path
    """
    from pxr import Sdf, Usd, UsdUtils

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in USD_SUFFIXES:
        raise InputError(f"a USD file ends in .usda, .usdc or .usdz, got {path.name!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent, prefix=f".{path.name}.") as tmp:
        tmp = Path(tmp)
        relative = f"{path.stem}_textures"
        texture_paths = _write_textures(asset, tmp / relative, relative)
        layer_path = tmp / (path.stem + (".usdc" if suffix == ".usdz" else suffix))
        layer = Sdf.Layer.CreateNew(str(layer_path))
        stage = Usd.Stage.Open(layer)
        _author(stage, asset, texture_paths)
        try:
            layer.Save()
        except Exception as exc:  # usd-core's Tf error for a full disk: the OSError it is
            raise (as_write_error(exc, path) or exc) from None
        del stage, layer
        if suffix == ".usdz":
            package = tmp / path.name
            if not UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(str(layer_path)), str(package)):
                raise RuntimeError(f"usd-core could not package {path}")
            os.replace(package, path)
            return path
        if texture_paths:
            target = path.parent / relative
            if target.exists():
                shutil.rmtree(target)
            os.replace(tmp / relative, target)
        os.replace(layer_path, path)
    return path
