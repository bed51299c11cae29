"""A course autograder: grades a submission against this reference, safely, in Gradescope's format.

    python -m autograder submit.zip            # every test, the two retrainings included
    python -m autograder submit.zip --quick    # without the retrainings

How a course runs it, the points, the isolation and its limits: docs/grading.md.
"""
