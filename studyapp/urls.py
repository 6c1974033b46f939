"""URL map: dashboard, participant links, auth, admin."""

from __future__ import annotations

from django.contrib import admin
from django.contrib.auth import views as auth_views
from django.urls import include, path
from django.views.generic import RedirectView

from studyapp.views import audit, coding, dashboard, data, generator, join, monitor, responses

dashboard_patterns = (
    [
        path("", dashboard.study_list, name="study_list"),
        path("studies/new/", dashboard.study_create, name="study_create"),
        path("studies/<slug:slug>/", dashboard.study_detail, name="study_detail"),
        path("studies/<slug:slug>/status/", dashboard.study_status, name="study_status"),
        path("studies/<slug:slug>/join-link/", dashboard.study_join_link, name="study_join_link"),
        path("studies/<slug:slug>/participants/", dashboard.participant_list, name="participant_list"),
        path("studies/<slug:slug>/enroll/", dashboard.participant_enroll, name="participant_enroll"),
        path("monitor/", monitor.monitor_index, name="monitor"),
        path("monitor/<int:session_id>/", monitor.monitor_session, name="monitor_session"),
        path("studies/<slug:slug>/participants/<str:code>/", responses.participant_detail,
             name="participant_detail"),
        path("studies/<slug:slug>/participants/<str:code>/erase/", responses.participant_erase,
             name="participant_erase"),
        path("studies/<slug:slug>/participants/<str:code>/link/", dashboard.participant_link_reveal,
             name="participant_link_reveal"),
        path("studies/<slug:slug>/participants/<str:code>/responses/<int:response_id>/exclude/",
             responses.response_exclude, name="response_exclude"),
        path("studies/<slug:slug>/participants/<str:code>/responses/<int:response_id>/restore/",
             responses.response_restore, name="response_restore"),
        path("studies/<slug:slug>/participants/<str:code>/sessions/<int:index>/game-done/",
             responses.session_game_done, name="session_game_done"),
        path("studies/<slug:slug>/data/", data.data_page, name="data"),
        path("studies/<slug:slug>/data/export/", data.export_start, name="export_start"),
        path("studies/<slug:slug>/data/report/", data.report_start, name="report_start"),
        path("studies/<slug:slug>/data/pilot/", data.pilot_start, name="pilot_start"),
        path("studies/<slug:slug>/data/power/", data.power_start, name="power_start"),
        path("studies/<slug:slug>/data/jobs/<uuid:job_id>/", data.job_status, name="job_status"),
        path("studies/<slug:slug>/data/jobs/<uuid:job_id>/files/<str:name>", data.job_file, name="job_file"),
        path("studies/<slug:slug>/coding/", coding.coding, name="coding"),
        path("studies/<slug:slug>/coding/codes/", coding.code_save, name="code_save"),
        path("studies/<slug:slug>/coding/codes/delete/", coding.code_delete, name="code_delete"),
        path("studies/<slug:slug>/coding/assign/", coding.code_assign, name="code_assign"),
        path("studies/<slug:slug>/coding/unassign/", coding.code_unassign, name="code_unassign"),
        path("studies/<slug:slug>/audit/", audit.audit_log, name="audit_log"),
        path("generator/", generator.generator_status, name="generator_status"),
        path("generator/retry/", generator.generator_retry, name="generator_retry"),
    ],
    "dashboard",
)

urlpatterns = [
    path("", RedirectView.as_view(pattern_name="dashboard:study_list", permanent=False)),
    path("dashboard/", include(dashboard_patterns)),
    path("p/", include("studyapp.participant_urls")),
    path("join/<str:code>/", join.join, name="join"),
    path("join/<str:code>/end/<slug:kind>/", join.join_ending, name="join_ending"),
    path("accounts/login/", auth_views.LoginView.as_view(), name="login"),
    path("accounts/logout/", auth_views.LogoutView.as_view(), name="logout"),
    path("admin/", admin.site.urls),
]
