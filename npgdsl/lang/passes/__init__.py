"""The front-end passes, one module each (the order is npgdsl.lang.driver.PASSES)."""
