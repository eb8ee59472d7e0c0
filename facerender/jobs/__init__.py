"""Frames as jobs: plan them, run them (here, or on a cluster), write what comes back.

- ``plan``     :class:`FrameJob`, :func:`plan_frames`, the --resume :func:`settings_hash`
- ``workers``  :class:`RenderWorker` (a renderer built once), :class:`MeshWorker`
- ``sink``     :class:`FrameSink` (EXR + previews), :class:`MeshSink` (OBJ/PLY)
- ``local``    :func:`run_local`: this process, a writer thread
- ``render``   :func:`render_script` (``facerender render``), :func:`render_frames`
"""

from .plan import FrameJob, frame_name, plan_frames, settings_hash
from .render import RenderResult, render_frames, render_script

__all__ = ["FrameJob", "frame_name", "plan_frames", "settings_hash", "RenderResult", "render_frames",
           "render_script"]
