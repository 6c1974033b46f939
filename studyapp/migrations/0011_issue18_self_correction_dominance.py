"""Design choices made visible (issue 18): Study.self_correction and Study.dominance_rule.

Studies that existed keep what they ran with (the robot corrected its own off-centre blocks at
once; the dominance sum with ties to the participant, which is also the paper's rule); new
studies get the paper-closest defaults (mistakes left in sight until the board is full).
"""

from django.db import migrations, models

CORRECTION_CHOICES = [
    ("at_end", "At the end: its mistakes stay in sight during the game, fixed once the board is full (paper)"),
    ("now", "At once: the robot re-centres a block it placed off-centre straight away"),
    ("human", "Left to the participant: the robot never re-centres its own blocks"),
]
CORRECTION_HELP = "When the robot re-centres a block it placed off-centre itself."
DOMINANCE_CHOICES = [
    ("sum", "Extroversion minus agreeableness; a tie lets the participant start (paper)"),
    ("sum_robot_ties", "Extroversion minus agreeableness; a tie lets the robot start"),
    ("either_pole", "The robot starts if it is extrovert or disagreeable"),
    ("human_first", "The participant always starts"),
]
DOMINANCE_HELP = "Who places the first block, from the robot's personality."


class Migration(migrations.Migration):

    dependencies = [
        ('studyapp', '0010_issue16c_retention_erasure'),
    ]

    operations = [
        migrations.AddField(
            model_name='study',
            name='self_correction',
            field=models.CharField(choices=CORRECTION_CHOICES, default='now', help_text=CORRECTION_HELP,
                                   max_length=12),
        ),
        migrations.AlterField(
            model_name='study',
            name='self_correction',
            field=models.CharField(choices=CORRECTION_CHOICES, default='at_end', help_text=CORRECTION_HELP,
                                   max_length=12),
        ),
        migrations.AddField(
            model_name='study',
            name='dominance_rule',
            field=models.CharField(choices=DOMINANCE_CHOICES, default='sum', help_text=DOMINANCE_HELP,
                                   max_length=16),
        ),
    ]
