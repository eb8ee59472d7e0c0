"""Readers and writers of the thesis' files (.spl, .au, .mus, .file, .scr), and loading a
whole rig from them (:func:`facerender.files.rig.load_rig`)."""
