"""Study.pole_rule: studies that existed keep the rule they ran with ("catalogue"); new ones draw."""

from django.db import migrations, models

CHOICES = [
    ("weighted", "Weighted draw: each action expresses one of the robot's poles, drawn by |weight| (paper)"),
    ("catalogue", "Catalogue pole: an action expresses its own pole when the robot has it"),
]
HELP = "Which of the robot's poles shapes each action's behavioural parameters."


class Migration(migrations.Migration):

    dependencies = [
        ('studyapp', '0004_thematic_coding'),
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
    ]
