# The module itself: its version, and the exception type errors arrive as.
import dem


def test_version_is_the_projects():
    parts = dem.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)
    assert isinstance(dem.source_version, str) and dem.source_version


def test_engine_errors_are_runtime_errors():
    assert issubclass(dem.Error, RuntimeError)


def test_thread_count_is_settable_and_refuses_zero():
    n = dem.get_num_threads()
    dem.set_num_threads(1)
    assert dem.get_num_threads() == 1
    dem.set_num_threads(n)
    try:
        dem.set_num_threads(0)
    except dem.Error as e:
        assert "at least 1" in str(e)
    else:
        raise AssertionError("set_num_threads(0) was accepted")
