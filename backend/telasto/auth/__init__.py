"""Team mode: who is asking (``access.Principal``), what they may do (``access.allowed``), and the users,
tokens and projects behind it (``service``)."""
