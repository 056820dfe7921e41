"""Shared fixtures. The head is built once per session (and cached on disk between runs).
The input and mapping tests get the simulated MIDI backend, the control space and a face state;
the take tests an OpenFace 2 clip written by the tests (tests/openface_support.py)."""

import pytest

from puppeteer.face.controls import FaceState
from puppeteer.inputs.midi import simbackend
from puppeteer.mapping.space import mapping_space


@pytest.fixture(scope="session")
def head():
    from puppeteer.face.head import build_head
    return build_head(0)


@pytest.fixture
def sim():
    """The simulated MIDI backend, emptied before and after each test."""
    simbackend.reset()
    yield simbackend
    simbackend.reset()


@pytest.fixture
def space():
    return mapping_space()


@pytest.fixture
def state(space):
    return FaceState(space)


@pytest.fixture(scope="session")
def openface_csv(tmp_path_factory):
    """An OpenFace 2 FeatureExtraction CSV with smiles and blinks at known times (openface_support)."""
    from tests.openface_support import write_openface
    return write_openface(tmp_path_factory.mktemp("openface") / "clip.csv")
