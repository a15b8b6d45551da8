# The flow-graph stepper (issue 3) lives here; nothing yet.
