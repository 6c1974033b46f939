"""Thematic coding of the open answers: the codebook and its assignments."""
