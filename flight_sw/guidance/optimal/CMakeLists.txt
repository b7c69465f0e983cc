# optimal guidance (Ipopt)
