"""npgdsl: a declarative language and compiler for locomotor neural circuits."""

__version__ = "0.1.0"
