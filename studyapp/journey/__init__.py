"""The participant's journey: consent, demographics, where they are, the questionnaire host."""
