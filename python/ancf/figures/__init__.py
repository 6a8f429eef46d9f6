"""Figure scripts: no physics here, each returns its headline numbers so tests can smoke-run it."""
