"""Readers and writers of the thesis' files (.spl, .au, .mus, .file, .scr)."""
