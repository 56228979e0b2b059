"""Where the routes meet: scenes, reconciliation, studies, reports and the ``flexsat`` CLI."""
