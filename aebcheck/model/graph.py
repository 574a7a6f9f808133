"""Directed graphs as the semantic checks see them: ``node -> successors``.

The graphs are small (the steps of a chain, the requirements, the functions'
inputs), but the walks are iterative so that a long chain cannot exhaust the
recursion limit.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

Graph = Mapping[str, Iterable[str]]


def find_cycle(graph: Graph) -> list[str] | None:
    """A cycle ``[a, b, a]`` in ``graph``, or None; successors that are not nodes
    of ``graph`` are ignored. Iterative depth-first search, nodes in ``graph``'s order."""
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    for root in graph:
        if state.get(root):
            continue
        stack: list[tuple[str, Iterable[str]]] = [(root, iter(graph.get(root, ())))]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next((n for n in it if n in graph), None)
            if nxt is None:
                state[node] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                path = [n for n, _ in stack]
                return [*path[path.index(nxt) :], nxt]
            elif not state.get(nxt):
                state[nxt] = 1
                stack.append((nxt, iter(graph.get(nxt, ()))))
    return None


def reachable(graph: Graph, start: str) -> set[str]:
    """Every node reachable from ``start`` along the edges of ``graph``, ``start`` included."""
    seen, todo = {start}, [start]
    while todo:
        for n in graph.get(todo.pop(), ()):
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


__all__ = ["Graph", "find_cycle", "reachable"]
