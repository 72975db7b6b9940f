"""Test support shared by the test directories (``tests/`` is on the path: ``from testkit.postgres import ...``).

- ``postgres``: a private schema in the shared PostgreSQL ``test`` database, a private queue name on Redis.
- ``stand_in``: fast stand-in runners whose answers are known exactly, and running queued jobs in-process.
- ``app``: the one app factory (``app_on(engine, queue_dir=..., overrides=...)``).
- ``browser_tools``: headless Debian chromium, screenshots, free ports; ``fake_api``: the stand-in API of the
  viewer's browser tests.
"""
