#!/usr/bin/env python
"""Django's command-line entry point for PersonaLab."""

import os
import sys


def main() -> None:
    """Run a management command with PersonaLab's settings."""
    os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")
    from django.core.management import execute_from_command_line

    from studyapp.infra.private_files import use_private_umask

    use_private_umask()  # the database, logs, exports and keys under var/ are the owner's only

    execute_from_command_line(sys.argv)


if __name__ == "__main__":
    main()
