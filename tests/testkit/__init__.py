"""Test support shared by the test directories (``tests/`` is on the path: ``from testkit.postgres import ...``).

- ``postgres``: a private schema in the shared PostgreSQL ``test`` database, a private queue name on Redis.
- ``stand_in``: fast stand-in runners whose answers are known exactly, and running queued jobs in-process.
"""
