"""Django admin for every model: researchers can inspect and correct anything by hand."""

from __future__ import annotations

from django.contrib import admin

from studyapp import models


class ConditionInline(admin.TabularInline):
    model = models.Condition
    extra = 0


class PersonalityInline(admin.TabularInline):
    model = models.Personality
    extra = 0


@admin.register(models.Study)
class StudyAdmin(admin.ModelAdmin):
    list_display = ("name", "slug", "status", "language", "sessions_per_participant", "created_at")
    search_fields = ("name", "slug")
    inlines = [ConditionInline, PersonalityInline]


class ScheduleEntryInline(admin.TabularInline):
    model = models.ScheduleEntry
    extra = 0


@admin.register(models.ScheduleRow)
class ScheduleRowAdmin(admin.ModelAdmin):
    list_display = ("study", "condition", "index", "pilot")
    list_filter = ("study", "condition", "pilot")
    inlines = [ScheduleEntryInline]


class SessionInline(admin.TabularInline):
    model = models.Session
    extra = 0
    fields = ("index", "personality", "status", "seed", "started_at", "ended_at")
    readonly_fields = ("seed",)


@admin.register(models.Participant)
class ParticipantAdmin(admin.ModelAdmin):
    list_display = ("code", "study", "condition", "pilot", "status", "consent_at")
    list_filter = ("study", "condition", "pilot", "status")
    search_fields = ("code",)
    exclude = ("token",)  # the secret link only through the dashboard's audited reveal
    inlines = [SessionInline]


@admin.register(models.Session)
class SessionAdmin(admin.ModelAdmin):
    list_display = ("participant", "index", "personality", "status", "attempt", "started_at", "ended_at")
    list_filter = ("status", "participant__study")


@admin.register(models.SessionEvent)
class SessionEventAdmin(admin.ModelAdmin):
    list_display = ("session", "seq", "t", "kind")
    list_filter = ("kind",)


@admin.register(models.AuditEntry)
class AuditEntryAdmin(admin.ModelAdmin):
    list_display = ("at", "chain", "seq", "actor_label", "action", "target", "entry_hash")
    list_filter = ("action",)

    def has_change_permission(self, request: object, obj: object = None) -> bool:
        """The audit log is append-only."""
        return False

    def has_delete_permission(self, request: object, obj: object = None) -> bool:
        """The audit log is append-only."""
        return False


admin.site.register(models.Condition)
admin.site.register(models.Personality)


@admin.register(models.CodebookEntry)
class CodebookEntryAdmin(admin.ModelAdmin):
    list_display = ("study", "code", "label", "category", "opposite")
    list_filter = ("study",)


@admin.register(models.CodeAssignment)
class CodeAssignmentAdmin(admin.ModelAdmin):
    list_display = ("session", "code", "coder", "created_at")
    list_filter = ("code__study",)
