"""docs/python.md agrees with the code: its example is python/examples/random_piles.py
and its reference is what tools/python/make_reference.py makes of the docstrings."""

import importlib.util

from conftest import SOURCE_DIR

PAGE = (SOURCE_DIR / "docs" / "python.md").read_text()


def test_the_example_on_the_page_is_the_example_file():
    example = (SOURCE_DIR / "python" / "examples" / "random_piles.py").read_text()
    assert "```python\n" + example + "```" in PAGE


def test_the_reference_on_the_page_is_the_docstrings():
    spec = importlib.util.spec_from_file_location("make_reference", SOURCE_DIR / "tools" / "python" / "make_reference.py")
    make_reference = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_reference)
    assert make_reference.section() in PAGE, "run tools/python/make_reference.py --write docs/python.md"
