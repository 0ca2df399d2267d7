# Type stubs of the Python module learn2drive (python/learn2drive_module.cpp), for type checkers and
# editors: cmake --install puts them beside the module as the stub-only package
# learn2drive-stubs/__init__.pyi (PEP 561: mypy finds a stub-only package in site-packages or on
# PYTHONPATH; a lone learn2drive.pyi it does not). Units as in the module: m, m/s, m/s^2, s, rad.
# tests/python/stubs_test.py checks that every public name, parameter name, default and type here
# matches the built module, so a binding changed without this file fails ctest (python.stubs).
# Number arguments are SupportsFloat: the module takes a float, an int, a NumPy scalar, anything
# with __float__, but raises TypeError for a bool (which a type checker cannot tell from an int).
from typing import SupportsFloat, TypedDict, overload

__version__: str
build_git_commit: str

class Error(RuntimeError):
    """A Learn2Drive error (the C++ l2d::Error); bad input raises its subclass InputError."""

class InputError(Error, ValueError):
    """Bad input (the C++ l2d::InputError): a value out of range, a bad file; also a ValueError."""

def controller_names() -> list[str]: ...
def controller_summary(name: str) -> str: ...
class _ControllerParam(TypedDict):
    name: str  # its unit in the suffix, e.g. 'r_mps'
    default: float
    min: float
    max: float
    description: str

def controller_params(name: str) -> list[_ControllerParam]: ...
def controller_reads_phi(name: str) -> bool: ...
def parse_angle(text: str) -> float: ...
def data_path(relative: str) -> str: ...
def default_lstm_model_path() -> str: ...

class Controller:
    def __init__(self, name: str, phi_rad: SupportsFloat = 0.0, model_path: str = "",
                 params: dict[str, SupportsFloat] = {}) -> None: ...
    def step(self, gap_m: SupportsFloat, speed_mps: SupportsFloat, leader_speed_mps: SupportsFloat,
             dt_s: SupportsFloat) -> float:
        """Acceleration [m/s^2] for the next tick of dt_s [s]."""
    def reset(self) -> None: ...
    def leader_changed(self) -> None: ...
    def check_step(self, dt_s: SupportsFloat) -> None: ...
    @property
    def name(self) -> str: ...

class SafetyFilterParams:
    av_decel_mps2: float
    leader_decel_mps2: float
    margin_m: float
    max_decel_mps2: float
    def __init__(self, av_decel_mps2: SupportsFloat = 6.0, leader_decel_mps2: SupportsFloat = 9.0,
                 margin_m: SupportsFloat = 2.0, max_decel_mps2: SupportsFloat = 9.0) -> None: ...

class SafetyFilter:
    @overload
    def __init__(self, params: SafetyFilterParams) -> None: ...
    @overload
    def __init__(self, av_decel_mps2: SupportsFloat = 6.0, leader_decel_mps2: SupportsFloat = 9.0,
                 margin_m: SupportsFloat = 2.0, max_decel_mps2: SupportsFloat = 9.0) -> None: ...
    def filter(self, gap_m: SupportsFloat, speed_mps: SupportsFloat, leader_speed_mps: SupportsFloat,
               a_cmd_mps2: SupportsFloat, dt_s: SupportsFloat) -> float:
        """The filtered acceleration [m/s^2], never above a_cmd_mps2."""
    @property
    def interventions(self) -> int: ...
    @property
    def last_intervened(self) -> bool: ...
    @property
    def params(self) -> SafetyFilterParams: ...
    def reset(self) -> None: ...

class LstmState:
    def __init__(self) -> None: ...
    def reset(self) -> None: ...

class LstmNetwork:
    """Made by LstmNetwork.load(path) only: the module defines no constructor (LstmNetwork() raises TypeError)."""
    @staticmethod
    def load(path: str) -> LstmNetwork: ...
    def step(self, state: LstmState, gap_m: SupportsFloat, speed_mps: SupportsFloat, leader_speed_mps: SupportsFloat,
             phi_rad: SupportsFloat) -> float:
        """One step at the model's own dt_s [s]: advances state, returns the acceleration [m/s^2]."""
    @property
    def dt_s(self) -> float: ...
    @property
    def kernel_instruction_set(self) -> str: ...
    def envelope_mps2(self, phi_rad: SupportsFloat) -> tuple[float, float]: ...
    def controller(self, phi_rad: SupportsFloat) -> Controller: ...
