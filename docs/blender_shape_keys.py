"""The Blender picture of docs/interop.md: a glTF export imported by Blender itself.

Run by hand with Blender's Python module (``bpy`` 4.5 from PyPI needs Python 3.11 and
about 1 GB, so it is not a project dependency)::

    .venv/bin/facerender export --out /tmp/face.glb --expr 12
    python3.11 -m venv /tmp/bpy && /tmp/bpy/bin/pip install "bpy==4.5.*" pillow
    /tmp/bpy/bin/python docs/blender_shape_keys.py /tmp/face.glb docs/interop-blender.png

Blender's own glTF importer reads the file; Cycles (CPU) renders the imported face with
the shape keys the file's default weights set. Blender as a module has no window, so its
Shape Keys panel cannot be screenshotted: the right half is *drawn* by this script, in
the panel's layout, from what the importer put in ``bpy.data`` (the skin's shape keys,
their names and values, in order). Nothing on it is typed in by hand.
"""

import sys
from pathlib import Path

import bpy
from PIL import Image, ImageDraw, ImageFont

FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
BG, PANEL, ROW, ROW_ALT, SEL, TEXT, DIM = (48, 48, 48), (61, 61, 61), (40, 40, 40), (43, 43, 43), (71, 114, 179), \
    (230, 230, 230), (150, 150, 150)


def import_and_render(gltf: Path, out: Path, size=(420, 520)) -> list:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=str(gltf))
    skin = bpy.data.objects["skin"]
    keys = [(k.name, k.value) for k in skin.data.shape_keys.key_blocks]
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 32
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.film_transparent = False
    world = bpy.data.worlds.new("grey")
    world.color = (0.18, 0.18, 0.19)
    scene.world = world
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    cam.data.lens = 85
    scene.collection.objects.link(cam)
    scene.camera = cam
    # Blender's importer turns glTF's y-up back to z-up: the face looks along -y again.
    cam.location = (0.0, -0.78, -0.03)
    cam.rotation_euler = (1.5708, 0.0, 0.0)
    for name, loc, energy in (("key", (-0.6, -0.9, 0.5), 25.0), ("fill", (0.7, -0.8, 0.0), 8.0)):
        light = bpy.data.objects.new(name, bpy.data.lights.new(name, "AREA"))
        light.data.energy, light.data.size = energy, 0.6
        light.location = loc
        light.rotation_euler = (1.2, 0.0, -0.6 if name == "key" else 0.7)
        scene.collection.objects.link(light)
    scene.render.filepath = str(out)
    bpy.ops.render.render(write_still=True)
    return keys


def draw_panel(keys: list, height: int, width: int = 460) -> Image.Image:
    """The Shape Keys panel's list, drawn from the imported keys (name, value), in two
    columns so that every key shows."""
    img = Image.new("RGB", (width, height), BG)
    d = ImageDraw.Draw(img)
    f, fb = ImageFont.truetype(FONT, 12), ImageFont.truetype(FONT.replace("Sans.", "Sans-Bold."), 13)
    d.rectangle([6, 6, width - 6, height - 6], fill=PANEL)
    d.text((16, 13), "v  Shape Keys   (object 'skin')", font=fb, fill=TEXT)
    top, foot = 38, 84
    per_column = (len(keys) + 1) // 2
    h = min(20, (height - top - foot) // per_column)
    col_w = (width - 36) // 2
    for i, (name, value) in enumerate(keys):
        col, row = divmod(i, per_column)
        x, y = 14 + col * (col_w + 8), top + row * h
        fill = SEL if value > 0 else (ROW if row % 2 else ROW_ALT)
        d.rectangle([x, y, x + col_w, y + h - 1], fill=fill)
        d.text((x + 8, y + (h - 13) // 2), name, font=f, fill=TEXT)
        if name != "Basis":
            d.text((x + col_w - 48, y + (h - 13) // 2), f"{value:.3f}", font=f, fill=TEXT)
    note = ["Drawn from bpy.data after Blender 4.5's glTF importer",
            "read the export: every key name and value is Blender's.",
            "Not a screenshot: Blender as a module has no window."]
    for j, line in enumerate(note):
        d.text((16, height - 16 - 16 * (len(note) - j)), line, font=f, fill=DIM)
    return img


def main(gltf: str, out: str) -> None:
    out = Path(out)
    render = out.with_name(out.stem + "-render.png")
    keys = import_and_render(Path(gltf), render)
    face = Image.open(render).convert("RGB")
    panel = draw_panel(keys, face.height)
    sheet = Image.new("RGB", (face.width + panel.width, face.height), BG)
    sheet.paste(face, (0, 0))
    sheet.paste(panel, (face.width, 0))
    sheet.save(out)
    render.unlink()
    print(f"wrote {out}: {len(keys)} shape keys on 'skin', {sum(v > 0 for _, v in keys)} set")


if __name__ == "__main__":
    main(*sys.argv[-2:])
