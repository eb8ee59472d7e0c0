"""The editor in the browser (``facerender edit``): zippers, keyframes, the spline-molder.

- ``state``    :class:`EditorState` and its parts, pure Python (no browser): zipper drags,
  keyframes -> Script, spline-molder picking and constant-depth drags, undo
- ``view``     the sphere camera and the 3D cursor's ray arithmetic
- ``workdirs`` the only folders the page may read and write
- ``app``      :class:`EditorApp`: the state, its tabs (``tabs``), the drawing and the server composed
- ``server``   the loopback web server (token, Origin and Host checks); ``static`` the page
"""
