"""The one exception the readers raise for a file that is not what its format says, and
the check of a JSON document's format that raises it."""

import json


class FormatError(ValueError):
    """A run directory, frame file or report that does not follow its format.

    The message names the file and, where there is one, the key or dataset.
    """


def read_json_document(path, expected_format, expected_version):
    """The JSON object in `path` after checking its `format` and `format_version` keys."""
    with open(path, encoding="utf-8") as file:
        try:
            document = json.load(file)
        except json.JSONDecodeError as error:
            raise FormatError(f"{path}: not JSON ({error})") from error
    if not isinstance(document, dict) or document.get("format") != expected_format:
        raise FormatError(f"{path}: format: expected '{expected_format}'")
    if document.get("format_version") != expected_version:
        raise FormatError(f"{path}: format_version: expected {expected_version}, got "
                          f"{document.get('format_version')}")
    return document
