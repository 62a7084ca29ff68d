"""A .tflite model cut down to the outputs that are read: the same numbers, less work.

pose_landmark_full.tflite always computes all five of its outputs, and its segmentation head
works at the crop's full 256 x 256 resolution: measured on this project's 2-core machine it is
about half of the model's time per person (8.5 -> 4.6 ms with two XNNPACK threads), although
the mask is only read with with_segmentation=True. Dropping an output removes every operator
that only that output needs (reverse reachability from the kept outputs); the operators that
remain, their weights and their order are untouched, so the kept outputs are bit-identical to
the full model's (tests/pose/test_blazepose_speed.py compares them).

The cut is made in memory from the verified model file each time a model is loaded (about
0.1 s); nothing is written to disk and nothing is downloaded.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

#: A predicate on an output tensor's shape without the batch axis, e.g. (256, 256, 1).
ShapeTest = Callable[[tuple[int, ...]], bool]


def needed_operators(producer: dict[int, int], operator_inputs: list[list[int]],
                     outputs: Iterable[int]) -> set[int]:
    """Indices of the operators that the given output tensors depend on.

    producer maps a tensor index to the operator writing it; operator_inputs[k] lists operator
    k's input tensor indices (-1 = an optional input left out). Tensors without a producer are
    the graph's inputs or constants.
    """
    need: set[int] = set()
    stack = list(outputs)
    while stack:
        op = producer.get(int(stack.pop()))
        if op is not None and op not in need:
            need.add(op)
            stack.extend(i for i in operator_inputs[op] if i >= 0)
    return need


def prune_outputs(model: bytes, drop: ShapeTest) -> bytes:
    """The flatbuffer of `model` without the outputs whose shape `drop` accepts.

    Returns the model unchanged when it drops nothing. Only single-subgraph models are cut
    (both BlazePose models are); another model is returned unchanged.
    """
    import flatbuffers
    import numpy as np
    from ai_edge_litert import schema_py_generated as schema

    root = schema.ModelT.InitFromObj(schema.Model.GetRootAsModel(model, 0))
    if root.subgraphs is None or len(root.subgraphs) != 1:
        return model
    graph = root.subgraphs[0]
    outputs = [int(o) for o in graph.outputs]
    keep = [o for o in outputs if not drop(tuple(int(d) for d in graph.tensors[o].shape[1:]))]
    if len(keep) == len(outputs):
        return model
    operators = graph.operators or []
    producer = {int(t): k for k, op in enumerate(operators) for t in op.outputs}
    inputs = [[int(i) for i in op.inputs] for op in operators]
    need = needed_operators(producer, inputs, keep)
    graph.operators = [op for k, op in enumerate(operators) if k in need]
    graph.outputs = np.array(keep, dtype=np.int32)
    builder = flatbuffers.Builder(len(model) + 1024)
    builder.Finish(root.Pack(builder), file_identifier=b"TFL3")
    return bytes(builder.Output())


def load_pruned(model_path: Path, drop_shapes: Iterable[tuple[int, ...]]) -> bytes:
    """The model file's bytes without the outputs of the given shapes (batch axis left out)."""
    shapes = {tuple(s) for s in drop_shapes}
    data = Path(model_path).read_bytes()
    if not shapes:
        return data
    return prune_outputs(data, lambda shape: shape in shapes)
