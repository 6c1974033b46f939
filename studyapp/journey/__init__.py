"""The participant's journey: the public link and panels, consent, the device check, sessions in order, endings, withdrawal."""
