"""The audit log becomes a hash chain (one per study, one site-wide) that the database keeps append-only.

Existing entries are chained in the order they were written (time, then id); then triggers
refuse UPDATE and DELETE on the table (SQLite and PostgreSQL).
"""

import django.db.models.deletion
import django.utils.timezone
from django.conf import settings
from django.db import migrations, models

from studyapp.audit import append_only
from studyapp.audit.chain import GENESIS, chain_key, entry_hash


def chain_existing(apps, schema_editor):
    """Give every entry written before this migration its place and hashes in its study's chain."""
    entry_model = apps.get_model("studyapp", "AuditEntry")
    heads: dict[str, tuple[int, str]] = {}
    for entry in entry_model.objects.order_by("at", "id").iterator():
        key = chain_key(entry.study_id)
        length, prev = heads.get(key, (0, GENESIS))
        seq = length + 1
        digest = entry_hash(chain=key, seq=seq, prev_hash=prev, at=entry.at, actor_label=entry.actor_label,
                            study_id=entry.study_id, action=entry.action, target=entry.target,
                            data_hash=entry.data_hash, details=entry.details)
        entry_model.objects.filter(pk=entry.pk).update(chain=key, seq=seq, prev_hash=prev, entry_hash=digest)
        heads[key] = (seq, digest)
    apps.get_model("studyapp", "AuditChain").objects.bulk_create(
        [apps.get_model("studyapp", "AuditChain")(key=k, length=n, head_hash=h) for k, (n, h) in heads.items()])


def triggers_install(apps, schema_editor):
    append_only.install(schema_editor.connection)


def triggers_remove(apps, schema_editor):
    append_only.remove(schema_editor.connection)


class Migration(migrations.Migration):

    dependencies = [
        ('studyapp', '0006_issue18_design_choices'),
        migrations.swappable_dependency(settings.AUTH_USER_MODEL),
    ]

    operations = [
        migrations.CreateModel(
            name='AuditChain',
            fields=[
                ('id', models.BigAutoField(auto_created=True, primary_key=True, serialize=False, verbose_name='ID')),
                ('key', models.CharField(max_length=40, unique=True)),
                ('length', models.PositiveBigIntegerField(default=0)),
                ('head_hash', models.CharField(max_length=64)),
            ],
        ),
        migrations.AddField(
            model_name='auditentry',
            name='chain',
            field=models.CharField(default='site', max_length=40),
            preserve_default=False,
        ),
        migrations.AddField(
            model_name='auditentry',
            name='entry_hash',
            field=models.CharField(default='', max_length=64),
            preserve_default=False,
        ),
        migrations.AddField(
            model_name='auditentry',
            name='prev_hash',
            field=models.CharField(default='', max_length=64),
            preserve_default=False,
        ),
        migrations.AddField(
            model_name='auditentry',
            name='seq',
            field=models.PositiveBigIntegerField(default=0),
            preserve_default=False,
        ),
        migrations.AlterField(
            model_name='auditentry',
            name='actor',
            field=models.ForeignKey(blank=True, db_constraint=False, null=True, on_delete=django.db.models.deletion.DO_NOTHING, related_name='+', to=settings.AUTH_USER_MODEL),
        ),
        migrations.AlterField(
            model_name='auditentry',
            name='at',
            field=models.DateTimeField(default=django.utils.timezone.now, editable=False),
        ),
        migrations.AlterField(
            model_name='auditentry',
            name='study',
            field=models.ForeignKey(blank=True, db_constraint=False, null=True, on_delete=django.db.models.deletion.DO_NOTHING, related_name='audit', to='studyapp.study'),
        ),
        migrations.RunPython(chain_existing, migrations.RunPython.noop),
        migrations.AddConstraint(
            model_name='auditentry',
            constraint=models.UniqueConstraint(fields=('chain', 'seq'), name='audit_chain_seq_unique'),
        ),
        migrations.RunPython(triggers_install, triggers_remove),
    ]
