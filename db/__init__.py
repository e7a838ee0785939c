"""The job store and result cache: SQLModel tables and every query, on SQLite.

models      the tables: ``Job`` (one per case id) and ``CaseResult`` (summary, series blob)
store       ``Store``: the engine with SQLite's pragmas, and all reads and writes
"""
