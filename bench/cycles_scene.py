"""Render our scene with Blender Cycles: run by Blender's Python (``bpy``), not ours.

    python bench/cycles_scene.py SCENE.json JOBS.json TIMINGS.json

``SCENE.json`` is what :func:`bench.bench_cycles.describe` wrote from the very dict that
Mitsuba loads (``facerender.render.scene.build_scene_dict``): the camera, the rectangles
(area lights, the backdrop, the mouth and nostril backings), the eye spheres, the ambient
light and the face mesh (``face.npz`` beside it: positions, normals, faces). Each job of
``JOBS.json`` (``spp``, ``seed``, ``denoise``, ``out``) is rendered to a scene-linear EXR;
the wall and CPU seconds of each ``bpy.ops.render.render`` call (Cycles' scene sync and BVH
build included, as our per-frame mesh update and BVH rebuild are on our side) go to
``TIMINGS.json``. The first call (kernel loading) is a 1-spp warm-up, left out.

How our materials map to Cycles (as far as the two renderers allow):

- Mitsuba's one-sided ``area`` rectangle -> a quad with an Emission shader of the same
  colour, strength 1 (what a camera sees is the radiance itself), emitting from its front
  only; the light tree samples it (emission sampling FRONT).
- ``facephong`` kd/pi + ks (n+2)/(2 pi) cos^n -> Diffuse(kd) + Glossy(ks, Beckmann) with
  alpha = sqrt(2 / (n + 2)) (Walter et al. 2007, eq. 33), Blender roughness = sqrt(alpha).
- The eyes' smooth ``plastic`` (IOR 1.376) over the eye texture -> Principled BSDF,
  roughness 0, the same IOR, the texture as vertex colours of a UV sphere.
- ``diffuse`` -> Diffuse BSDF; ``constant`` -> the world colour.
- Path length: Mitsuba's ``max_depth`` d is Cycles' ``max_bounces`` d - 1.
"""

import json
import sys
import time
from pathlib import Path

import bpy
import numpy as np


def _mesh_object(name, verts, faces, normals=None):
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(map(float, v)) for v in verts], [], [tuple(map(int, f)) for f in faces])
    me.update()
    if normals is not None:
        me.shade_smooth()
        me.normals_split_custom_set_from_vertices([tuple(map(float, n)) for n in normals])
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def _material(name):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    return mat, nt, out


def _diffuse(name, rgb):
    mat, nt, out = _material(name)
    d = nt.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (*rgb, 1.0)
    nt.links.new(d.outputs[0], out.inputs["Surface"])
    return mat


def _emitter(name, rgb):
    """Emission on the front side only (Mitsuba's area emitter is one-sided)."""
    mat, nt, out = _material(name)
    em = nt.nodes.new("ShaderNodeEmission")
    em.inputs["Color"].default_value = (*rgb, 1.0)
    em.inputs["Strength"].default_value = 1.0
    black = nt.nodes.new("ShaderNodeBsdfDiffuse")
    black.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    geo = nt.nodes.new("ShaderNodeNewGeometry")
    mix = nt.nodes.new("ShaderNodeMixShader")
    nt.links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
    nt.links.new(em.outputs[0], mix.inputs[1])
    nt.links.new(black.outputs[0], mix.inputs[2])
    nt.links.new(mix.outputs[0], out.inputs["Surface"])
    mat.cycles.emission_sampling = "FRONT"
    return mat


def _phong(name, kd, ks, roughness):
    mat, nt, out = _material(name)
    d = nt.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (*kd, 1.0)
    g = nt.nodes.new("ShaderNodeBsdfAnisotropic")  # "Glossy BSDF" in the UI
    g.distribution = "BECKMANN"
    g.inputs["Color"].default_value = (*ks, 1.0)
    g.inputs["Roughness"].default_value = float(roughness)
    add = nt.nodes.new("ShaderNodeAddShader")
    nt.links.new(d.outputs[0], add.inputs[0])
    nt.links.new(g.outputs[0], add.inputs[1])
    nt.links.new(add.outputs[0], out.inputs["Surface"])
    return mat


def _eye(name, ior):
    mat, nt, out = _material(name)
    p = nt.nodes.new("ShaderNodeBsdfPrincipled")
    p.inputs["Roughness"].default_value = 0.0
    p.inputs["IOR"].default_value = float(ior)
    attr = nt.nodes.new("ShaderNodeAttribute")
    attr.attribute_name = "albedo"
    nt.links.new(attr.outputs["Color"], p.inputs["Base Color"])
    nt.links.new(p.outputs[0], out.inputs["Surface"])
    return mat


def _sphere(name, matrix, texture, rings=48, segments=96):
    """A UV sphere, pole on local +z, coloured by ``texture`` rows in theta / pi."""
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    local = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    m = np.asarray(matrix, float)
    world = local @ m[:3, :3].T + m[:3, 3]
    normals = local @ np.linalg.inv(m[:3, :3])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    faces = []
    for i in range(rings):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            faces.append((a, a + segments, b + segments, b))  # outward (counter-clockwise)
    ob = _mesh_object(name, world, faces, normals)
    tex = np.asarray(texture, float)
    rows = np.minimum((t.ravel() / np.pi * len(tex)).astype(int), len(tex) - 1)
    col = ob.data.color_attributes.new("albedo", "FLOAT_COLOR", "POINT")
    col.data.foreach_set("color", np.concatenate([tex[rows], np.ones((len(rows), 1))], 1).ravel().astype(np.float32))
    return ob


def build(desc: dict, folder: Path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    cyc = sc.cycles
    cyc.device = "CPU"
    sc.render.threads_mode = "FIXED"
    sc.render.threads = int(desc.get("threads", 2))
    cyc.use_adaptive_sampling = False  # every pixel gets the spp asked for, as ours
    cyc.pixel_filter_type = "BOX"
    depth = int(desc["max_depth"])
    cyc.max_bounces = cyc.diffuse_bounces = cyc.glossy_bounces = depth - 1
    cyc.transmission_bounces = cyc.transparent_max_bounces = depth - 1
    sc.render.resolution_x, sc.render.resolution_y = desc["width"], desc["height"]
    sc.render.resolution_percentage = 100
    sc.render.film_transparent = False
    sc.view_settings.view_transform = "Standard"
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.image_settings.color_depth = "32"
    sc.render.image_settings.color_mode = "RGB"

    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*desc.get("ambient", (0.0, 0.0, 0.0)), 1.0)
    bg.inputs["Strength"].default_value = 1.0
    sc.world = world

    cam = desc["camera"]
    cd = bpy.data.cameras.new("camera")
    cd.sensor_fit = "VERTICAL"
    cd.angle_y = np.radians(cam["fov"])
    cd.clip_start, cd.clip_end = 0.01, 100.0
    co = bpy.data.objects.new("camera", cd)
    o, t, up = (np.asarray(cam[k], float) for k in ("origin", "target", "up"))
    fwd = (t - o) / np.linalg.norm(t - o)
    right = np.cross(fwd, up)
    right /= np.linalg.norm(right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, np.cross(right, fwd), -fwd, o
    from mathutils import Matrix

    co.matrix_world = Matrix(m.tolist())
    sc.collection.objects.link(co)
    sc.camera = co

    for q in desc["quads"]:
        ob = _mesh_object(q["name"], q["corners"], [(0, 1, 2, 3)])
        if q.get("emission") is not None:
            ob.data.materials.append(_emitter(q["name"], q["emission"]))
        else:
            ob.data.materials.append(_diffuse(q["name"], q["albedo"]))
    for s in desc["spheres"]:
        ob = _sphere(s["name"], s["matrix"], s["texture"])
        ob.data.materials.append(_eye(s["name"], s["ior"]))
    f = desc["face"]
    arr = np.load(folder / f["npz"])
    ob = _mesh_object("face", arr["positions"], arr["faces"], arr["normals"])
    ob.data.materials.append(_phong("skin", f["kd"], f["ks"], f["roughness"]))
    return sc


def run(scene_json, jobs_json, timings_json):
    scene_json = Path(scene_json)
    desc = json.loads(scene_json.read_text())
    jobs = json.loads(Path(jobs_json).read_text())
    sc = build(desc, scene_json.parent)
    cyc = sc.cycles
    tmp = scene_json.parent / "warmup.exr"
    cyc.samples, cyc.use_denoising = 1, False
    sc.render.filepath = str(tmp)
    bpy.ops.render.render(write_still=True)
    times = []
    for job in jobs:
        cyc.samples = int(job["spp"])
        cyc.seed = int(job["seed"])
        cyc.use_denoising = bool(job.get("denoise", False))
        if cyc.use_denoising:
            cyc.denoiser = "OPENIMAGEDENOISE"
            cyc.denoising_input_passes = "RGB_ALBEDO_NORMAL"
            cyc.denoising_prefilter = "ACCURATE"
            sc.view_layers[0].cycles.denoising_store_passes = False
        sc.render.filepath = str(job["out"])
        w, c = time.perf_counter(), time.process_time()
        bpy.ops.render.render(write_still=True)
        times.append({**job, "wall": time.perf_counter() - w, "cpu": time.process_time() - c})
        print(f"cycles {job['spp']} spp seed {job['seed']} denoise {cyc.use_denoising}: "
              f"{times[-1]['wall']:.2f} s", flush=True)
    Path(timings_json).write_text(json.dumps(times, indent=1))


if __name__ == "__main__":
    run(*sys.argv[1:4])
