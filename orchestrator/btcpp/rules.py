"""What BehaviorTree.CPP 4.10 allows in a name, and how it reads an attribute value.

Shared by the tree reader (a name BT.CPP would refuse is refused when the tree is validated), the
registry (a plug-in type's name), the exporter and the importer of BT.CPP XML::

    >>> forbidden_char("pick.part")
    '.'
    >>> btcpp_name("pick part.v2")
    'pick_part_v2'
    >>> reads_as_key(' {part} ')
    True

The rules are BT.CPP's own (``docs/name_validation_rules.md`` and ``TreeNode::isBlackboardPointer``
of the 4.10.0 source): a model name (a node type, a tree ID) or a port name has none of space,
tab, newline, ``< > & " ' / \\ : * ? |`` nor ``.`` nor a control character; a model is not called
``Root``; a port name does not start with a digit and is not one of BT.CPP's own attributes.
"""

from __future__ import annotations

import re

#: Characters BT.CPP 4.10 refuses in model (node type, tree) names and port names.
FORBIDDEN_CHARS = frozenset(" \t\n\r<>&\"'/\\:*?|.")
#: Attributes BT.CPP reads itself on every node: a port cannot be called so.
RESERVED_ATTRIBUTES = frozenset(
    {
        "ID",
        "name",
        "_description",
        "_skipIf",
        "_successIf",
        "_failureIf",
        "_while",
        "_onSuccess",
        "_onFailure",
        "_onHalted",
        "_post",
        "_autoremap",
        "__shared_blackboard",
    }
)
#: BT.CPP's prefix of a value that is JSON (``basic_types.h``, ``convertFromString``).
JSON_PREFIX = "json:"


def forbidden_char(name: str) -> str | None:
    """The first character of ``name`` that BT.CPP refuses in a model or port name, or None."""
    for c in name:
        if c in FORBIDDEN_CHARS or ord(c) < 32 or ord(c) == 127:
            return c
    return None


def btcpp_name(name: str) -> str:
    """``name`` with each character BT.CPP refuses replaced by ``_`` (the did-you-mean)."""
    out = "".join("_" if forbidden_char(c) else c for c in name) or "_"
    return "Root_" if out == "Root" else out


def model_name_problem(name: str) -> str | None:
    """Why BT.CPP would refuse ``name`` as a node type or tree ID, or None if it would not."""
    if not name:
        return "it is empty"
    c = forbidden_char(name)
    if c is not None:
        return f"BehaviorTree.CPP refuses {c!r} in a name"
    if name == "Root":
        return "'Root' is reserved by BehaviorTree.CPP"
    return None


def port_name_problem(name: str) -> str | None:
    """Why BT.CPP would refuse or drop ``name`` as a port name, or None if it would not."""
    problem = model_name_problem(name) if name != "Root" else None
    if problem is not None:
        return problem
    if name[0].isdigit():
        return "BehaviorTree.CPP refuses a port name that starts with a digit"
    if name in RESERVED_ATTRIBUTES:
        return f"'{name}' is an attribute BehaviorTree.CPP reads itself"
    return None


_KEY_TEXT = re.compile(r"^ *\{.+\} *$", re.DOTALL)


def reads_as_key(text: str) -> bool:
    """Whether BT.CPP reads the attribute value ``text`` as a blackboard key (``{...}``)."""
    return len(text) >= 3 and _KEY_TEXT.match(text) is not None
