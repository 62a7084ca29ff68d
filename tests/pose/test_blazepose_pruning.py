"""The landmark model cut to the outputs that are read gives the full model's numbers exactly."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import ModelFilesMissing
from clinic_app.pose.blazepose.pruning import load_pruned, needed_operators, prune_outputs
from clinic_app.pose.blazepose.roi import Region
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file

SEGMENTATION = (256, 256, 1)
HEATMAP = (64, 64, 39)


def _model_files() -> dict:
    from clinic_app.pose.models import verify_model_files

    try:
        return verify_model_files()
    except ModelFilesMissing as exc:
        pytest.skip(exc.user_message)


def _interpreter(content: bytes):
    from ai_edge_litert.interpreter import Interpreter

    interpreter = Interpreter(model_content=content, num_threads=1)
    interpreter.allocate_tensors()
    return interpreter


def _outputs(interpreter, image: np.ndarray) -> dict[tuple[int, ...], np.ndarray]:
    interpreter.set_tensor(interpreter.get_input_details()[0]["index"], image)
    interpreter.invoke()
    return {
        tuple(int(v) for v in d["shape"][1:]): interpreter.get_tensor(d["index"]).copy()
        for d in interpreter.get_output_details()
    }


def test_needed_operators_follow_the_graph_back_from_the_outputs():
    # op0: t0 -> t1; op1: t1 -> t2 (output A); op2: t1 -> t3 (output B); op3: t3 -> t4
    producer = {1: 0, 2: 1, 3: 2, 4: 3}
    inputs = [[0], [1, -1], [1], [3]]
    assert needed_operators(producer, inputs, [2]) == {0, 1}
    assert needed_operators(producer, inputs, [4]) == {0, 2, 3}
    assert needed_operators(producer, inputs, [0]) == set()


def test_pruned_landmark_model_matches_the_full_model_on_a_real_crop():
    """Cut the mask (and the heatmap): fewer operators, the same bits on the outputs kept."""
    import cv2

    from clinic_app.pose.blazepose.roi import crop

    path = _model_files()["pose_landmark_full.tflite"]
    full_bytes = path.read_bytes()
    with FrameSource(shared_file("pose2sim/multi_cam01.mp4"), max_long_side=640) as source:
        _, frame = next(iter(source))
    h, w = frame.shape[:2]
    patch = crop(frame, Region(w / 2, h / 2, 0.6 * max(w, h), 0.1), 256, replicate=True)
    image = (cv2.cvtColor(patch, cv2.COLOR_BGR2RGB).astype(np.float32) / 255.0)[None]

    full = _outputs(_interpreter(full_bytes), image)
    assert SEGMENTATION in full and HEATMAP in full
    for drop in ({SEGMENTATION}, {SEGMENTATION, HEATMAP}):
        content = load_pruned(path, drop)
        assert len(content) < len(full_bytes)
        pruned = _outputs(_interpreter(content), image)
        assert set(pruned) == set(full) - drop
        for shape, values in pruned.items():
            np.testing.assert_array_equal(values, full[shape], err_msg=str(shape))


def test_nothing_to_drop_leaves_the_model_as_it_is():
    path = _model_files()["pose_detection.tflite"]
    data = path.read_bytes()
    assert load_pruned(path, []) == data
    assert prune_outputs(data, lambda shape: shape == (999,)) is data


def test_landmark_model_loads_the_mask_head_only_when_asked():
    from clinic_app.pose.blazepose.landmarks import LandmarkModel

    path = _model_files()["pose_landmark_full.tflite"]
    model = LandmarkModel(path, num_threads=1)
    assert model.outputs == {"heatmap"}
    assert LandmarkModel(path, num_threads=1, refine=False).outputs == set()
    frame = np.full((480, 640, 3), 127, np.uint8)
    region = Region(320.0, 240.0, 300.0, 0.0)
    plain = model.run(frame, region)
    assert plain.segmentation is None
    masked = model.run(frame, region, with_segmentation=True)
    assert model.outputs == {"heatmap", "segmentation"}
    assert masked.segmentation is not None and masked.segmentation.shape == (256, 256)
    np.testing.assert_array_equal(masked.keypoints_2d, plain.keypoints_2d)
    np.testing.assert_array_equal(masked.world, plain.world)
