"""The front-end passes, one module each (the order is npgdsl.frontend.PASSES)."""
