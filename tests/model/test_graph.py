"""The graph helpers of the semantic checks: cycles and reachability."""

from aebcheck.model.graph import find_cycle, reachable


def test_find_cycle():
    assert find_cycle({"a": ["b"], "b": ["c"], "c": []}) is None
    assert find_cycle({"a": ["b"], "b": ["a"]}) == ["a", "b", "a"]
    assert find_cycle({"a": ["a"]}) == ["a", "a"]
    assert find_cycle({"x": ["y"], "y": [], "a": ["b"], "b": ["c"], "c": ["b"]}) == ["b", "c", "b"]


def test_find_cycle_ignores_successors_outside_the_graph():
    assert find_cycle({"a": ["zz", "b"], "b": []}) is None


def test_find_cycle_walks_a_long_chain_without_recursion():
    n = 50_000  # far beyond the recursion limit
    chain = {f"s{k}": [f"s{k + 1}"] for k in range(n)} | {f"s{n}": ["s0"]}
    cycle = find_cycle(chain)
    assert cycle is not None and cycle[0] == cycle[-1] == "s0" and len(cycle) == n + 2


def test_reachable_includes_the_start_and_follows_every_edge():
    graph = {"a": ["b", "c"], "b": ["d"], "c": ["d"], "d": [], "e": ["a"]}
    assert reachable(graph, "a") == {"a", "b", "c", "d"}
    assert reachable(graph, "d") == {"d"}
    assert reachable(graph, "e") == {"e", "a", "b", "c", "d"}
    assert reachable({"a": ["x"]}, "a") == {"a", "x"}  # a successor need not be a node
    assert reachable({}, "q") == {"q"}
