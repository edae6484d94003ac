# The typed list of methods and Estimate(method, ...).
