# one line per case
