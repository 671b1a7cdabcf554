"""The project's .proto files for the league's messages and their generated code
(regenerate with ``python -m ssl_env.league.proto.generate``)."""
