"""The one exception the readers raise for a file that is not what its format says."""


class FormatError(ValueError):
    """A run directory, frame file or report that does not follow its format.

    The message names the file and, where there is one, the key or dataset.
    """
