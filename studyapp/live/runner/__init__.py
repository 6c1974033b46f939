"""Runs one live session in a worker: build its parts, play the game, tear down."""
