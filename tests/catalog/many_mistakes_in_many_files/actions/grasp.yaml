summary: [oops
