"""Exchange with other tools: USD and glTF out (a blendshape per zipper), FACS AU tracks in.

- ``asset``       :class:`Asset`, what an export holds, as plain arrays
- ``blendshapes`` in-betweens at the A-E levels, their blend (UsdSkel's rule)
- ``build``       an Asset from a Face: every part, every zipper, the motion
- ``usd``         :func:`write_usd` (.usda, .usdc, .usdz; UsdGeom, UsdSkel, UsdShade)
- ``gltf``        :func:`write_gltf` (.gltf, .glb; morph targets with targetNames)
- ``validate``    usdchecker's validators, the Khronos glTF-Validator
- ``arkit``       FACS AU -> ARKit-52 names
- ``materials``   the renderer's looks as PBR materials
"""
