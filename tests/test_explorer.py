"""The Explorer base draws lazily: the first picture comes after the subclass's whole constructor, so a
subclass may set the state ``draw`` needs after ``super().__init__``; the old order (state first) works
as before, and a constructor that draws itself is not drawn twice."""

from __future__ import annotations

import ipywidgets
import pytest

from tippetop.widgets import Explorer


def _controls():
    return {"x": ipywidgets.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.1)}


class StateAfter(Explorer):
    def __init__(self, x: float = 0.5) -> None:
        super().__init__(_controls(), figsize=(2.0, 1.5), dpi=50, values={"x": x})
        self.scale = 3.0  # set after the base constructor: draw needs it
        self.draws = 0

    def draw(self, x: float) -> None:
        self.draws += 1
        (ax,) = self.fresh_axes()
        ax.plot([0, 1], [0, self.scale * x])


class StateBefore(Explorer):
    def __init__(self) -> None:
        self.scale = 2.0
        self.draws = 0
        super().__init__(_controls(), figsize=(2.0, 1.5), dpi=50)

    def draw(self, x: float) -> None:
        self.draws += 1
        (ax,) = self.fresh_axes()
        ax.plot([0, 1], [0, self.scale * x])


class DrawsItself(StateBefore):
    def __init__(self) -> None:
        super().__init__()
        self.update(x=0.2)


def test_state_set_after_the_base_constructor_is_there_for_the_first_draw():
    ex = StateAfter(0.4)
    assert ex.draws == 1
    (line,) = ex.figure.axes[0].lines
    assert line.get_ydata()[1] == pytest.approx(1.2)
    assert ex.png().startswith(b"\x89PNG")


def test_state_set_before_works_as_before_and_is_drawn_once():
    assert StateBefore().draws == 1
    ex = DrawsItself()  # its own update counts; the lazy first draw sees it and draws nothing more
    assert ex.draws == 1 and ex.values() == {"x": 0.2}


def test_bad_initial_values_are_refused_before_anything_is_drawn():
    with pytest.raises(ValueError, match="x"):
        StateAfter(1.5)


class NoInit(StateBefore.__base__):  # Explorer itself, without an __init__ of its own
    def draw(self, x: float) -> None:
        (ax,) = self.fresh_axes()
        ax.plot([0, 1], [0, x])


def test_a_subclass_without_its_own_init_is_drawn_and_signatures_are_kept():
    import inspect

    ex = NoInit(_controls(), figsize=(2.0, 1.5), dpi=50)
    assert len(ex.figure.axes[0].lines) == 1
    # the wrapped constructors keep their signatures (the API page and the accepts table read them)
    assert list(inspect.signature(StateAfter).parameters) == ["x"]
    assert list(inspect.signature(NoInit).parameters)[:2] == ["controls", "figsize"]
