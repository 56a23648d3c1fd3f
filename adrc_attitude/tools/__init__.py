# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The command-line tools, one per file (each also ``python -m adrc_attitude.tools.<name>``)."""
