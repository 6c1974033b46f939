"""The participant's journey: public link and panels, consent, device check, sessions in order, endings."""
