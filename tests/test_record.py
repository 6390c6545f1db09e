"""casplan.record: the data classes every stage uses behave like dataclasses."""
import pytest

from casplan.record import FrozenInstanceError, as_dict, field, fields, record, replace


@record(frozen=True, slots=True)
class Point:
    x: int
    y: int = 0


@record
class Bag:
    name: str
    items: list = field(default_factory=list)


def test_frozen_records_compare_and_hash_by_value():
    assert Point(1, 2) == Point(1, 2) and Point(1) == Point(1, 0)
    assert Point(1, 2) != Point(2, 1)
    assert len({Point(1, 2), Point(1, 2), Point(3)}) == 2
    assert repr(Point(1, 2)) == "Point(x=1, y=2)"
    with pytest.raises(FrozenInstanceError):
        Point(1).x = 5
    assert not hasattr(Point(1), "__dict__")


def test_mutable_records_get_fresh_defaults_and_no_hash():
    a, b = Bag("a"), Bag("b")
    a.items.append(1)
    assert b.items == [] and a == Bag("a", [1])
    with pytest.raises(TypeError):
        hash(a)


def test_fields_replace_and_as_dict():
    p = Point(1, 2)
    assert fields(p) == ("x", "y")
    assert replace(p, y=5) == Point(1, 5)
    assert as_dict(p) == {"x": 1, "y": 2}


def test_a_record_is_not_equal_to_another_class_with_the_same_values():
    @record(frozen=True)
    class Other:
        x: int
        y: int = 0
    assert Point(1, 2) != Other(1, 2)


def test_classes_of_one_shape_keep_their_own_field_names_and_defaults():
    """Each class's __init__ takes its own field names and defaults."""
    @record(frozen=True)
    class Pair:
        left: int
        right: int = 7

    @record(frozen=True)
    class Span:
        start: int
        end: int = 9

    @record
    class Counted:
        name: str
        seen: list = field(default_factory=list)

        def __post_init__(self):
            self.seen.append(self.name)

    assert (Pair(1).left, Pair(1).right, Span(2).start, Span(2).end) == (1, 7, 2, 9)
    assert Span(end=3, start=4) == Span(4, 3) and Pair(right=1, left=2) == Pair(2, 1)
    assert Counted("a").seen == ["a"] and Counted("b").seen == ["b"]
    with pytest.raises(TypeError, match="start"):
        Span()
    with pytest.raises(TypeError, match="unexpected keyword argument 'left'"):
        Span(left=1)
