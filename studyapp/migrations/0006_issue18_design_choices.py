"""Design choices made visible (issue 18): Study.pole_rule and Study.memory_persistence.

Studies that existed keep what they ran with (the catalogue pole rule, a fresh memory every
session); new studies get the paper-closest defaults (the weighted draw, memory carried over).
"""

from django.db import migrations, models

CHOICES = [
    ("weighted", "Weighted draw: each action expresses one of the robot's poles, drawn by |weight| (paper)"),
    ("catalogue", "Catalogue pole: an action expresses its own pole when the robot has it"),
]
HELP = "Which of the robot's poles shapes each action's behavioural parameters."
MEMORY_CHOICES = [
    ("participant", "Carried over: a session starts from the memory the participant's last session ended with"),
    ("session", "Fresh: every session starts from the initial memory"),
]
MEMORY_HELP = "Whether the robot's Episodic Memory of a participant carries over from one session to the next."


class Migration(migrations.Migration):

    dependencies = [
        ('studyapp', '0005_issue15_public_link_dropouts'),
    ]

    operations = [
        migrations.AddField(
            model_name='study',
            name='pole_rule',
            field=models.CharField(choices=CHOICES, default='catalogue', help_text=HELP, max_length=12),
        ),
        migrations.AlterField(
            model_name='study',
            name='pole_rule',
            field=models.CharField(choices=CHOICES, default='weighted', help_text=HELP, max_length=12),
        ),
        migrations.AddField(
            model_name='study',
            name='memory_persistence',
            field=models.CharField(choices=MEMORY_CHOICES, default='session', help_text=MEMORY_HELP, max_length=12),
        ),
        migrations.AlterField(
            model_name='study',
            name='memory_persistence',
            field=models.CharField(choices=MEMORY_CHOICES, default='participant', help_text=MEMORY_HELP,
                                   max_length=12),
        ),
    ]
