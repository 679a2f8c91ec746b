"""The nominal disturbance observer (DOB) of (dobcontrol)-(dob): its exact sampled stability map."""
