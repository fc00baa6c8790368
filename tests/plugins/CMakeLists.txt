# Test-only plugins (test doubles); built into build/tests/plugins.
