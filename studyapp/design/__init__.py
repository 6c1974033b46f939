"""Study design: conditions and personalities, the counterbalanced schedule, enrollment."""
